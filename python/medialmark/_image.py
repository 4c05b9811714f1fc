"""What an image file holds, from its header bytes: format, size, and whether it is in colour.

medialmark decodes images in Rust (the ``image`` crate), which turns a colour picture into grey
levels without a word. Masks are grey or binary; a colour photograph given as a path must be
refused like the same photograph given as an (H, W, 3) array. Pillow is not a runtime
dependency, so the few header fields needed are read here: PNG (colour type, and the palette of
a palette image), JPEG (components of the frame header), BMP (bit count and palette), GIF (the
colour table), TIFF (photometric interpretation, samples per pixel, colour map) and PNM/PAM.
A palette image counts as grey when every palette entry has r = g = b (the MPEG-7 GIFs, 1-bit
BMPs). Whether there is an alpha channel or a transparent colour is reported too: the core reads
transparent pixels as background (``src/mask.rs``), so such an image is a mask whatever its
colours (a sprite).
"""

from __future__ import annotations

import os
import struct
from dataclasses import dataclass
from typing import BinaryIO

__all__ = ["ImageInfo", "image_info"]


@dataclass(frozen=True)
class ImageInfo:
    """Header facts of an image file.

    Attributes
    ----------
    format
        ``"png"``, ``"jpeg"``, ``"bmp"``, ``"gif"``, ``"tiff"`` or ``"pnm"``.
    width, height
        Size in pixels.
    colour
        Whether the pixels have colour (not only grey levels, with or without alpha).
    kind
        A few words on the pixel type, for messages (``"RGB"``, ``"palette of colours"``...).
    alpha
        Whether the image has an alpha channel or a transparent colour.
    """

    format: str
    width: int
    height: int
    colour: bool
    kind: str
    alpha: bool = False


def _grey_triples(table: bytes, step: int) -> bool:
    """Whether every entry (r, g, b in the first three bytes of ``step``) of a palette is grey."""
    return all(table[i] == table[i + 1] == table[i + 2] for i in range(0, len(table) - 2, step))


def _png(fh: BinaryIO) -> ImageInfo | None:
    head = fh.read(26)
    if len(head) < 26 or head[12:16] != b"IHDR":
        return None
    width, height = struct.unpack(">II", head[16:24])
    colour_type = head[25]
    kinds = {0: "grey", 2: "RGB", 3: "palette", 4: "grey with alpha", 6: "RGBA"}
    kind = kinds.get(colour_type, f"colour type {colour_type}")
    colour, alpha = colour_type in (2, 3, 6), colour_type in (4, 6)
    fh.seek(8)
    while True:  # PLTE and tRNS (transparency) come before the first IDAT
        chunk = fh.read(8)
        if len(chunk) < 8:
            break
        length, name = struct.unpack(">I4s", chunk)
        if name == b"IDAT":
            break
        if name == b"PLTE" and colour_type == 3:
            grey = _grey_triples(fh.read(length), 3)
            colour, kind = not grey, "palette of " + _of(grey)
            fh.seek(4, os.SEEK_CUR)
        else:
            alpha = alpha or name == b"tRNS"
            fh.seek(length + 4, os.SEEK_CUR)
    return ImageInfo("png", width, height, colour, kind, alpha)


def _of(grey: bool) -> str:
    return "grey levels" if grey else "colours"


def _jpeg(fh: BinaryIO) -> ImageInfo | None:
    fh.seek(2)
    sof = {0xC0, 0xC1, 0xC2, 0xC3, 0xC5, 0xC6, 0xC7, 0xC9, 0xCA, 0xCB, 0xCD, 0xCE, 0xCF}
    while True:
        byte = fh.read(1)
        if not byte:
            return None
        if byte != b"\xff":
            continue
        marker = fh.read(1)
        while marker == b"\xff":
            marker = fh.read(1)
        if not marker:
            return None
        m = marker[0]
        if m in (0x01, 0xD8) or 0xD0 <= m <= 0xD7:
            continue  # no length field
        if m == 0xD9:
            return None
        raw = fh.read(2)
        if len(raw) < 2:
            return None
        (length,) = struct.unpack(">H", raw)
        if m in sof:
            body = fh.read(6)
            if len(body) < 6:
                return None
            _precision, height, width, components = struct.unpack(">BHHB", body)
            kind = {1: "grey", 3: "YCbCr colour", 4: "CMYK"}.get(
                components, f"{components} channels"
            )
            return ImageInfo("jpeg", width, height, components >= 3, kind)
        fh.seek(length - 2, os.SEEK_CUR)


def _bmp(fh: BinaryIO) -> ImageInfo | None:
    head = fh.read(54)
    if len(head) < 26:
        return None
    (dib,) = struct.unpack("<I", head[14:18])
    if dib == 12:
        width, height, _planes, bits = struct.unpack("<HHHH", head[18:26])
        entry, used = 3, 0
    elif len(head) >= 50:
        width, height, _planes, bits = struct.unpack("<iiHH", head[18:30])
        (used,) = struct.unpack("<I", head[46:50])
        entry = 4
    else:
        return None
    width, height = abs(width), abs(height)
    if bits > 8:
        return ImageInfo("bmp", width, height, True, f"{bits}-bit colour")
    fh.seek(14 + dib)
    table = fh.read(entry * (used or 2**bits))
    grey = _grey_triples(table, entry)  # entries are (b, g, r[, 0]): grey iff equal
    return ImageInfo("bmp", width, height, not grey, f"{bits}-bit palette of " + _of(grey))


def _gif(fh: BinaryIO) -> ImageInfo | None:
    head = fh.read(13)
    if len(head) < 13:
        return None
    width, height, packed = struct.unpack("<HHB", head[6:11])
    table = fh.read(3 * 2 ** ((packed & 7) + 1)) if packed & 0x80 else None
    alpha = False
    while True:  # up to the first frame: its transparency, and its table if there is no global
        block = fh.read(1)
        if block == b"\x21":
            label = fh.read(1)
            first = True
            while True:
                size = fh.read(1)
                if not size or size == b"\x00":
                    break
                data = fh.read(size[0])
                if label == b"\xf9" and first and data:
                    alpha = bool(data[0] & 1)  # graphic control: transparent colour flag
                first = False
        elif block == b"\x2c":
            desc = fh.read(9)
            if len(desc) == 9 and desc[8] & 0x80:
                table = fh.read(3 * 2 ** ((desc[8] & 7) + 1))
            break
        else:
            break
    if table is None:
        return ImageInfo("gif", width, height, False, "no colour table", alpha)
    grey = _grey_triples(table, 3)
    return ImageInfo("gif", width, height, not grey, "palette of " + _of(grey), alpha)


def _tiff(fh: BinaryIO) -> ImageInfo | None:
    head = fh.read(8)
    order = "<" if head[:2] == b"II" else ">"
    (magic, ifd) = struct.unpack(order + "HI", head[2:8])
    if magic != 42:
        return None  # BigTIFF and others: left to the decoder
    fh.seek(ifd)
    raw = fh.read(2)
    if len(raw) < 2:
        return None
    (count,) = struct.unpack(order + "H", raw)
    tags: dict[int, tuple[int, int, bytes]] = {}
    for _ in range(count):
        entry = fh.read(12)
        if len(entry) < 12:
            return None
        tag, typ, n = struct.unpack(order + "HHI", entry[:8])
        tags[tag] = (typ, n, entry[8:])

    def value(tag: int, default: int) -> int:
        if tag not in tags:
            return default
        typ, _n, data = tags[tag]
        fmt = order + ("H" if typ == 3 else "I")
        return int(struct.unpack(fmt, data[: struct.calcsize(fmt)])[0])

    width, height = value(256, 0), value(257, 0)
    samples = value(277, 1)
    photometric = value(262, 2 if samples >= 3 else 1)
    alpha = value(338, 0) in (1, 2)  # ExtraSamples: associated or unassociated alpha
    if photometric in (0, 1):
        return ImageInfo("tiff", width, height, False, "grey", alpha)
    if photometric == 3 and 320 in tags:
        _typ, n, _data = tags[320]
        fh.seek(value(320, 0))
        cmap = struct.unpack(order + f"{n}H", fh.read(2 * n))
        third = n // 3
        grey = cmap[:third] == cmap[third : 2 * third] == cmap[2 * third :]
        return ImageInfo("tiff", width, height, not grey, "palette of " + _of(grey), alpha)
    kinds = {2: "RGB", 3: "palette", 5: "CMYK", 6: "YCbCr colour", 8: "CIELab colour"}
    return ImageInfo("tiff", width, height, True, kinds.get(photometric, "colour"), alpha)


def _pnm(fh: BinaryIO) -> ImageInfo | None:
    data = fh.read(4096)
    magic = data[:2]
    if magic == b"P7":
        fields: dict[str, str] = {}
        for line in data[2:].split(b"\n"):
            words = line.split()
            if words and words[0] == b"ENDHDR":
                break
            if len(words) >= 2:
                fields[words[0].decode("ascii", "replace")] = words[1].decode("ascii", "replace")
        depth = int(fields.get("DEPTH", "1"))
        tupl = fields.get("TUPLTYPE", "")
        colour = tupl.startswith("RGB") or (depth >= 3 and not tupl.startswith("GRAY"))
        width, height = int(fields.get("WIDTH", "0")), int(fields.get("HEIGHT", "0"))
        alpha = tupl.endswith("_ALPHA")
        return ImageInfo("pnm", width, height, colour, tupl or f"depth {depth}", alpha)
    tokens: list[bytes] = []
    for line in data[2:].split(b"\n"):
        tokens += line.split(b"#", 1)[0].split()
        if len(tokens) >= 2:
            break
    if len(tokens) < 2:
        return None
    colour = magic in (b"P3", b"P6")
    kind = "RGB" if colour else ("bitmap" if magic in (b"P1", b"P4") else "grey")
    return ImageInfo("pnm", int(tokens[0]), int(tokens[1]), colour, kind)


def image_info(path: str | os.PathLike[str]) -> ImageInfo | None:
    """Read the format, size and colour of an image file from its header.

    Parameters
    ----------
    path
        The file.

    Returns
    -------
    ImageInfo or None
        None when the bytes are not one of the formats above or the header is cut short (the
        decoder then reports what is wrong).

    Raises
    ------
    OSError
        When the file cannot be opened.
    """
    with open(path, "rb") as fh:
        sig = fh.read(8)
        fh.seek(0)
        readers = {
            b"\x89PNG\r\n\x1a\n": _png,
            b"\xff\xd8": _jpeg,
            b"BM": _bmp,
            b"GIF8": _gif,
            b"II*\x00": _tiff,
            b"MM\x00*": _tiff,
        }
        for magic, reader in readers.items():
            if sig.startswith(magic):
                try:
                    return reader(fh)
                except (struct.error, ValueError, OverflowError):
                    return None
        if len(sig) >= 2 and sig[:1] == b"P" and sig[1:2] in b"1234567":
            try:
                return _pnm(fh)
            except (ValueError, OverflowError):
                return None
    return None
