# SPDX-License-Identifier: MIT
"""The references for tests/test_seen.c, computed by scikit-image (Debian's python3-skimage).

Run with /usr/bin/python3 (Debian's numpy and skimage), never a virtual environment's python.
Files are raw little-endian arrays in DIR, written and read by the C test:

  ssim DIR W H [W H ...]
                 for the k-th size: xK.f32, yK.f32 (H x W, row-major) -> mapK.f32 (skimage's
                 full SSIM map); prints a line "mean M" for each: skimage's mean (the map
                 cropped by 5 px), or, for an image under the 11-pixel window, the mean of the
                 whole map
  lab DIR N      rgb.f32 (N x 3 linear Rec.709) -> lab_sk.f64 (skimage.color.rgb2lab of the
                 sRGB encoding) and lab_iec.f64 (skimage.color.xyz2lab of the XYZ given by the
                 Rec.709 primaries and the D65 white point, IEC 61966-2-1)

Exits 77 when numpy or skimage cannot be imported (the test then skips, or fails under CI).
"""
import os
import sys

try:
    import numpy as np
    from skimage.color import rgb2lab, xyz2lab
    from skimage.metrics import structural_similarity
except ImportError as e:  # pragma: no cover
    print("missing: %s (apt-get install python3-skimage python3-numpy)" % e)
    sys.exit(77)


def ssim(d, k, w, h):
    x = np.fromfile(os.path.join(d, "x%d.f32" % k), dtype="<f4").reshape(h, w)
    y = np.fromfile(os.path.join(d, "y%d.f32" % k), dtype="<f4").reshape(h, w)
    # The Gaussian window of sigma 1.5 truncated at 3.5 sigma has 11 taps; skimage refuses
    # images smaller than that unless win_size is given, which (gaussian weights, population
    # covariances) only sets the check and the crop of the mean, not the map.
    small = min(w, h) < 11
    win = 11 if not small else (min(w, h) if min(w, h) % 2 else min(w, h) - 1)
    mean, smap = structural_similarity(
        x.astype(np.float64), y.astype(np.float64), win_size=win, gaussian_weights=True,
        sigma=1.5, use_sample_covariance=False, data_range=1.0, full=True)
    smap.astype("<f4").tofile(os.path.join(d, "map%d.f32" % k))
    print("mean %.17g" % (smap.mean(dtype=np.float64) if small else mean))


def srgb_encode(c):
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)


def xyz_from_rec709():
    """The RGB -> XYZ matrix from the primaries' and white's chromaticities (Y of white 1)."""
    xy = np.array([[0.64, 0.33], [0.30, 0.60], [0.15, 0.06]])
    white = np.array([0.3127, 0.3290])
    prim = np.stack([xy[:, 0] / xy[:, 1], np.ones(3), (1 - xy.sum(1)) / xy[:, 1]])
    wxyz = np.array([white[0] / white[1], 1.0, (1 - white.sum()) / white[1]])
    return prim * np.linalg.solve(prim, wxyz), wxyz


def lab(d, n):
    rgb = np.fromfile(os.path.join(d, "rgb.f32"), dtype="<f4").reshape(n, 3).astype(np.float64)
    rgb = np.clip(rgb, 0, 1)
    np.ascontiguousarray(rgb2lab(srgb_encode(rgb)[None])[0]).astype("<f8").tofile(
        os.path.join(d, "lab_sk.f64"))
    m, wxyz = xyz_from_rec709()
    xyz = rgb @ m.T
    # skimage divides by its own rounded D65 white (0.95047, 1, 1.08883): hand it XYZ rescaled
    # so that the division is by the exact white of the primaries
    sk_white = np.array([0.95047, 1.0, 1.08883])
    xyz = xyz / wxyz * sk_white
    np.ascontiguousarray(xyz2lab(xyz[None])[0]).astype("<f8").tofile(
        os.path.join(d, "lab_iec.f64"))


def main(argv):
    if len(argv) >= 5 and len(argv) % 2 == 1 and argv[1] == "ssim":
        for k in range((len(argv) - 3) // 2):
            ssim(argv[2], k, int(argv[3 + 2 * k]), int(argv[4 + 2 * k]))
    elif len(argv) == 4 and argv[1] == "lab":
        lab(argv[2], int(argv[3]))
    else:
        print(__doc__, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
