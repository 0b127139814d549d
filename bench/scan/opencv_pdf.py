"""The OpenCV half of bench/scan's end-to-end case: photo (JPEG) -> one-page PDF, the same steps
as `docam scan photo.jpg -o out.pdf`: imread, detect with the tutorial recipe at 500 px,
warpPerspective (INTER_LINEAR) to A4 at 300 dpi (portrait or landscape as the page lies),
imencode JPEG (quality 90, docam's default), a minimal one-page PDF embedding the JPEG (DCTDecode).

    python opencv_pdf.py PHOTO OUT.pdf [--threads N]
"""

import argparse
import sys

import cv2
import numpy as np

import recipe

A4_PX = (2480, 3508)  # 210 x 297 mm at 300 dpi
A4_PT = (595.276, 841.89)


def write_pdf(path, jpeg, width, height, page_pt):
    """A one-page PDF showing the JPEG over the whole page."""
    pw, ph = page_pt
    content = f"q {pw:.3f} 0 0 {ph:.3f} 0 0 cm /Im0 Do Q".encode()
    objects = [
        b"<< /Type /Catalog /Pages 2 0 R >>",
        b"<< /Type /Pages /Kids [3 0 R] /Count 1 >>",
        f"<< /Type /Page /Parent 2 0 R /MediaBox [0 0 {pw:.3f} {ph:.3f}] "
        f"/Resources << /XObject << /Im0 4 0 R >> >> /Contents 5 0 R >>".encode(),
        f"<< /Type /XObject /Subtype /Image /Width {width} /Height {height} /ColorSpace /DeviceRGB "
        f"/BitsPerComponent 8 /Filter /DCTDecode /Length {len(jpeg)} >>\nstream\n".encode()
        + jpeg + b"\nendstream",
        f"<< /Length {len(content)} >>\nstream\n".encode() + content + b"\nendstream",
    ]
    out = bytearray(b"%PDF-1.4\n")
    offsets = []
    for i, body in enumerate(objects, 1):
        offsets.append(len(out))
        out += f"{i} 0 obj\n".encode() + body + b"\nendobj\n"
    xref = len(out)
    out += f"xref\n0 {len(objects) + 1}\n0000000000 65535 f \n".encode()
    for o in offsets:
        out += f"{o:010d} 00000 n \n".encode()
    out += f"trailer\n<< /Size {len(objects) + 1} /Root 1 0 R >>\nstartxref\n{xref}\n%%EOF\n".encode()
    with open(path, "wb") as f:
        f.write(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("photo")
    ap.add_argument("output")
    ap.add_argument("--threads", type=int, default=-1)
    a = ap.parse_args()
    if a.threads >= 0:
        cv2.setNumThreads(a.threads)
    image = cv2.imread(a.photo, cv2.IMREAD_COLOR)
    if image is None:
        sys.exit(f"cannot read {a.photo}")
    quad = recipe.detect(image)
    if quad is None:
        sys.exit("no page found")
    w, h = recipe.output_size(quad)
    (ow, oh), page = (A4_PX, A4_PT) if h >= w else ((A4_PX[1], A4_PX[0]), (A4_PT[1], A4_PT[0]))
    dst = np.array([[0, 0], [ow - 1, 0], [ow - 1, oh - 1], [0, oh - 1]], dtype=np.float32)
    m = cv2.getPerspectiveTransform(quad.astype(np.float32), dst)
    page_img = cv2.warpPerspective(image, m, (ow, oh), flags=cv2.INTER_LINEAR)
    ok, jpeg = cv2.imencode(".jpg", page_img, [cv2.IMWRITE_JPEG_QUALITY, 90])
    if not ok:
        sys.exit("JPEG encoding failed")
    write_pdf(a.output, jpeg.tobytes(), ow, oh, page)


if __name__ == "__main__":
    main()
