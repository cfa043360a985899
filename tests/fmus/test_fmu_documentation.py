"""Every FMU carries documentation/index.html and an icon where its standard puts them,
and the page documents exactly the interface its modelDescription declares."""
from __future__ import annotations

import struct
import zipfile
import zlib
from html.parser import HTMLParser

import pytest
from fmpy import read_model_description
from conftest import MODELS

FLAVOURS = {"pythonfmu": ("", 2), "native-fmi2": ("native/fmi2/", 2), "native-fmi3": ("native/fmi3/", 3)}
#: (FMU file in dist/, FMI version) of every FMU the build writes
FMUS = {f"{model}-{flavour}": (f"{folder}{model}.fmu", version)
        for model in MODELS for flavour, (folder, version) in FLAVOURS.items()}
FMUS.update({f"{name}-system": (f"native/{name}.fmu", 2) for name in ("EVCompressor", "EVCompressor2B")})
ICON = {2: "model.png", 3: "terminalsAndIcons/icon.png"}


class _Rows(HTMLParser):
    """The cells of every table row."""

    def __init__(self):
        super().__init__()
        self.rows, self._row, self._cell = [], None, None

    def handle_starttag(self, tag, attrs):
        if tag == "tr":
            self._row = []
        elif tag == "td" and self._row is not None:
            self._cell = ""

    def handle_endtag(self, tag):
        if tag == "td" and self._cell is not None:
            self._row.append(self._cell)
            self._cell = None
        elif tag == "tr" and self._row:
            self.rows.append(self._row)
            self._row = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data


def _png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    length, kind = struct.unpack(">I4s", data[8:16])
    assert kind == b"IHDR" and length == 13
    assert zlib.crc32(data[12:29]) == struct.unpack(">I", data[29:33])[0]
    width, height, depth, colour = struct.unpack(">IIBB", data[16:26])
    assert (depth, colour) == (8, 6)     # 8-bit RGBA
    return width, height


@pytest.mark.parametrize("fmu", FMUS)
def test_documentation_and_icon_inside(fmu_dir, fmu):
    name, version = FMUS[fmu]
    path = fmu_dir / name
    if not path.exists():
        pytest.skip(f"{path} not built (no C compiler)")
    with zipfile.ZipFile(path) as z:
        page = z.read("documentation/index.html").decode("utf-8")
        width, height = _png_size(z.read(ICON[version]))
    assert (width, height) == (128, 128)

    parser = _Rows()
    parser.feed(page)
    documented = {row[0].split("[")[0]: (row[1], row[2]) for row in parser.rows}
    declared = {v.name: (v.causality, v.declaredType.unit if v.declaredType and v.declaredType.unit else v.unit)
                for v in read_model_description(str(path)).modelVariables
                if v.name != "time" and v.causality != "local"}
    assert set(documented) == set(declared)
    for name, (causality, unit) in declared.items():
        assert documented[name] == (causality, unit or "1"), name
    assert "Equations in brief" in page and "Limits" in page and "Sources" in page


def test_each_model_has_its_own_icon_and_a_new_one_the_generic():
    """The registry's models and the system FMU each draw their own icon; a model without one (a new
    model, before it is given its own) gets the generic ring and hub, not a refusal to build."""
    from fmu_src.build_machinery.fmu_documentation import icon_rgba
    from rotorbearing.interface import registry
    icons = {name: icon_rgba(name).tobytes() for name in registry.NAMES + ("EVCompressor", "NoSuchModel")}
    assert len(set(icons.values())) == len(icons)
    generic = icon_rgba("NoSuchModel")
    assert generic[..., 3].mean() > 50       # drawn: a quarter of the square or more is opaque
