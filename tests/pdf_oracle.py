# SPDX-License-Identifier: MIT
"""What pikepdf (Debian's python3-pikepdf, on qpdf) reads in a separation's PDF, for
tests/test_cli_separate.c.

Run with /usr/bin/python3 (Debian's pikepdf), never a virtual environment's python.

  facts PDF        prints one JSON object: the PDF version, the page's boxes, the image's
                   DeviceN colorant names, its NChannel attributes (the MixingHints'
                   PrintingOrder and Solidities), its filter and DecodeParms, the overprint
                   settings of the graphics state the page's content sets before the image,
                   and the output intent (S, OutputConditionIdentifier, RegistryName or null)
  samples PDF OUT  writes the image's samples as qpdf decodes them (Flate and any predictor
                   undone) to OUT

Exits 77 when pikepdf cannot be imported (the test then skips, or fails under CI).
"""
import json
import sys

try:
    import pikepdf
except ImportError:
    print("pikepdf is missing (apt-get install python3-pikepdf)")
    sys.exit(77)


def plain(obj):
    """A pikepdf object as JSON-able Python: names as their text, arrays as lists."""
    if obj is None:
        return None
    if isinstance(obj, pikepdf.Name):
        return str(obj)
    if isinstance(obj, pikepdf.Array):
        return [plain(o) for o in obj]
    if isinstance(obj, pikepdf.Dictionary):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, bool):
        return obj
    if isinstance(obj, (int, float)):
        return obj
    try:
        return float(obj)
    except (TypeError, ValueError):
        return str(obj)


def image_of(pdf):
    page = pdf.pages[0]
    return page, page.Resources.XObject.Im0


def facts(path):
    pdf = pikepdf.open(path)
    page, im = image_of(pdf)
    cs = im.ColorSpace
    attrs = cs[4] if len(cs) > 4 else pikepdf.Dictionary()
    hints = attrs.get("/MixingHints", pikepdf.Dictionary())
    # the graphics state named by the content's "gs" before "Do"
    gstate = None
    for operands, op in pikepdf.parse_content_stream(page):
        if str(op) == "gs":
            gstate = page.Resources.ExtGState[str(operands[0])]
    oi = pdf.Root.OutputIntents[0]
    out = {
        "version": pdf.pdf_version,
        "media": plain(page.MediaBox),
        "bleed": plain(page.get("/BleedBox")),
        "trim": plain(page.get("/TrimBox")),
        "devicen": plain(cs[0]),
        "colorants": plain(cs[1]),
        "subtype": plain(attrs.get("/Subtype")),
        "printing_order": plain(hints.get("/PrintingOrder")),
        "solidities": plain(hints.get("/Solidities")),
        "filter": plain(im.get("/Filter")),
        "decode_parms": plain(im.get("/DecodeParms")),
        "overprint": plain(gstate) if gstate is not None else None,
        "intent_s": plain(oi.S),
        "condition": str(oi.OutputConditionIdentifier),
        "registry": str(oi.RegistryName) if "/RegistryName" in oi else None,
        "pages": len(pdf.pages),
    }
    print(json.dumps(out))


def samples(path, out_path):
    pdf = pikepdf.open(path)
    _, im = image_of(pdf)
    with open(out_path, "wb") as f:
        f.write(im.read_bytes())


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "facts":
        facts(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "samples":
        samples(sys.argv[2], sys.argv[3])
    else:
        print(__doc__)
        sys.exit(2)
