#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Whether images placed edge to edge show a seam in Ghostscript's and Poppler's renders: the
# option issue 20 weighed for the PDF (one image XObject a band, each its own zlib stream),
# not the one taken (src/press/sep_flate.c). Writes a 100 x 100 pt page holding one black
# DeviceGray image of 100 x 98 pixels, and the same page with the image cut into 7 bands of 14
# rows placed edge to edge (each band 100/7 pt high, so the edges fall between device pixels),
# renders both with `gs -sDEVICE=pgmraw` (GraphicsAlphaBits 1 and 4) and `pdftoppm -gray`
# (anti-aliased) at several resolutions, and counts the rows across the middle that are not
# black: a seam is such a row.
#   bench/band_seams.py [OUT_DIR]   (default a temporary folder)
import os
import subprocess
import sys
import tempfile


def write_pdf(path, bands, w_px=100, h_px=98, page=100.0):
    band_h = h_px // bands
    objs = [
        ("<< /Type /Catalog /Pages 2 0 R >>", None),
        ("<< /Type /Pages /Kids [3 0 R] /Count 1 >>", None),
    ]
    names = " ".join(f"/Im{b} {b + 5} 0 R" for b in range(bands))
    objs.append((f"<< /Type /Page /Parent 2 0 R /MediaBox [0 0 {page} {page}] "
                 f"/Resources << /XObject << {names} >> >> /Contents 4 0 R >>", None))
    content = "".join(f"q {page:.4f} 0 0 {page / bands:.4f} 0 {page - (b + 1) * page / bands:.4f}"
                      f" cm /Im{b} Do Q\n" for b in range(bands)).encode()
    objs.append((f"<< /Length {len(content)} >>", content))
    for _ in range(bands):
        data = bytes(w_px * band_h)
        objs.append((f"<< /Type /XObject /Subtype /Image /Width {w_px} /Height {band_h} "
                     f"/ColorSpace /DeviceGray /BitsPerComponent 8 /Length {len(data)} >>", data))
    out = bytearray(b"%PDF-1.6\n")
    offsets = []
    for n, (d, stream) in enumerate(objs, 1):
        offsets.append(len(out))
        out += f"{n} 0 obj\n{d}".encode()
        if stream is not None:
            out += b"\nstream\n" + stream + b"\nendstream"
        out += b"\nendobj\n"
    xref = len(out)
    out += f"xref\n0 {len(objs) + 1}\n0000000000 65535 f \n".encode()
    out += b"".join(f"{o:010d} 00000 n \n".encode() for o in offsets)
    out += (f"trailer\n<< /Size {len(objs) + 1} /Root 1 0 R >>\nstartxref\n{xref}\n%%EOF\n"
            .encode())
    with open(path, "wb") as f:
        f.write(out)


def seam_rows(pgm):
    """Rows whose middle half is not all black, and the lightest middle sample among them."""
    d = open(pgm, "rb").read()
    toks, i = [], 0
    while len(toks) < 4:
        while d[i:i + 1].isspace():
            i += 1
        if d[i:i + 1] == b"#":
            i = d.index(b"\n", i) + 1
            continue
        j = i
        while not d[j:j + 1].isspace():
            j += 1
        toks.append(d[i:j])
        i = j
    w, h, px = int(toks[1]), int(toks[2]), d[i + 1:]
    # the image covers the page: every row but the two at each page edge
    rows = [y for y in range(2, h - 2)
            if any(px[y * w + x] for x in range(w // 4, 3 * w // 4))]
    return len(rows), max((px[y * w + w // 2] for y in rows), default=0)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp()
    os.makedirs(out, exist_ok=True)
    print("| renderer | dpi | one image: seam rows | 7 bands: seam rows (lightest) |")
    print("|---|---|---|---|")
    for bands in (1, 7):
        write_pdf(os.path.join(out, f"bands{bands}.pdf"), bands)
    cases = [("gs, GraphicsAlphaBits 1", r, ["-dGraphicsAlphaBits=1"]) for r in (72, 101, 700, 2400)]
    cases += [("gs, GraphicsAlphaBits 4", r, ["-dGraphicsAlphaBits=4"]) for r in (72, 101, 700)]
    cases += [("pdftoppm (anti-aliased)", r, None) for r in (72, 101, 300, 700)]
    for name, res, gs_args in cases:
        found = []
        for bands in (1, 7):
            pdf = os.path.join(out, f"bands{bands}.pdf")
            base = os.path.join(out, f"b{bands}-{res}-{'gs' if gs_args else 'pp'}")
            if gs_args:
                subprocess.run(["gs", "-q", "-dNOPAUSE", "-dBATCH", "-sDEVICE=pgmraw", f"-r{res}"]
                               + gs_args + ["-o", base + ".pgm", pdf], check=True)
                found.append(seam_rows(base + ".pgm"))
            else:
                subprocess.run(["pdftoppm", "-gray", "-singlefile", "-r", str(res), pdf, base],
                               check=True)
                found.append(seam_rows(base + ".pgm"))
        print(f"| {name} | {res} | {found[0][0]} | {found[1][0]} ({found[1][1]}) |")


if __name__ == "__main__":
    main()
