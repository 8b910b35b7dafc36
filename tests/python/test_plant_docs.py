"""The NEDC baseline fuel each plant's model description (and so its
documentation/index.html) states is the one the FMU gives today."""

import pathlib
import re
import zipfile

import pytest
from fmpy import read_model_description

from powernet_fmu import PLANTS, quiet_callbacks, run_plant


@pytest.mark.parametrize("ident", PLANTS)
def test_stated_baseline_fuel_is_what_the_fmu_gives(fmu_dir, ident):
    path = pathlib.Path(fmu_dir) / f"{ident}.fmu"
    assert path.is_file(), f"{path} does not exist: build the FMUs with `cargo fmu`"
    md = read_model_description(str(path))
    m = re.search(r"uses (\d+\.\d) g of fuel on the NEDC at a 1 s step", md.description)
    assert m, f"{ident}: the description states no NEDC baseline fuel"
    stated = float(m.group(1))
    r = run_plant(path, "NEDC", 1.0, callbacks=quiet_callbacks())
    assert abs(r["m_fuel"] - stated) < 0.05, f"{ident}: states {stated} g, gives {r['m_fuel']:.2f} g"
    with zipfile.ZipFile(path) as z:
        html = z.read("documentation/index.html").decode()
    assert m.group(0) in html
