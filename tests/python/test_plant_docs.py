"""The NEDC baseline fuel each plant's model description (and so its
documentation/index.html) states is the one the FMU gives today; the
Parameters tables of docs/dynamic.md name every parameter of the dynamics
that the dynamic plants' model descriptions declare, and no other."""

import pathlib
import re
import xml.etree.ElementTree as ET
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


# --------------------------------------------------------------------------
# The dynamic plants' parameters in docs/dynamic.md.
# --------------------------------------------------------------------------

REPO = pathlib.Path(__file__).resolve().parents[2]
DYNAMIC_DOC = REPO / "docs" / "dynamic.md"
#: The Parameters tables of docs/dynamic.md that describe each dynamic
#: plant's dynamics (by their headings): the conventional vehicle's forward
#: drive train is every class's chassis, tire and driver.
DYNAMIC_TABLES = {
    "Conventional": ["### Parameters"],
    "SeriesHev": ["### Parameters", "### Parameters (series; every one our choice)"],
    "PowerSplitHev": ["### Parameters", "### Parameters (series/parallel; every one our choice)"],
    "ParallelHev": ["### Parameters", "### Parameters (parallel; every one our choice)"],
}


def parameter_names(ident):
    """The parameters of the source model description of `ident`."""
    root = ET.parse(REPO / "modelDescription" / f"{ident}.xml").getroot()
    return {v.get("name") for v in root.iter("ScalarVariable") if v.get("causality") == "parameter"}


def fmu_parameter_column(heading):
    """The names in backticks of the column "FMU parameter" of the table
    under `heading` in docs/dynamic.md."""
    lines = DYNAMIC_DOC.read_text().splitlines()
    assert heading in lines, f"docs/dynamic.md has no heading {heading!r}"
    i = lines.index(heading) + 1
    while not lines[i].startswith("|"):
        i += 1
    header = [c.strip() for c in lines[i].strip("|").split("|")]
    assert "FMU parameter" in header, f"{heading}: no column 'FMU parameter' in {header}"
    col = header.index("FMU parameter")
    names = set()
    for line in lines[i + 2:]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        names |= set(re.findall(r"`([^`]+)`", cells[col]))
    return names


@pytest.mark.parametrize("vehicle", DYNAMIC_TABLES)
def test_every_dynamics_parameter_is_in_the_docs_tables(vehicle):
    # The dynamics' own: what the dynamic plant has beyond the quasi-static one.
    own = parameter_names(f"{vehicle}DynamicPlant") - parameter_names(f"{vehicle}Plant")
    assert len(own) >= 14, own
    tables = [fmu_parameter_column(h) for h in DYNAMIC_TABLES[vehicle]]
    documented = set().union(*tables)
    assert not own - documented, f"{vehicle}DynamicPlant: not in docs/dynamic.md: {sorted(own - documented)}"
    # A class's own table names only its FMU's parameters.
    if len(tables) > 1:
        assert tables[1] <= own, f"{vehicle}: docs/dynamic.md names {sorted(tables[1] - own)}"


def test_the_docs_tables_name_only_parameters_of_the_dynamic_plants():
    every = set().union(*(parameter_names(f"{v}DynamicPlant") for v in DYNAMIC_TABLES))
    documented = set().union(*(fmu_parameter_column(h) for hs in DYNAMIC_TABLES.values() for h in hs))
    assert documented <= every, sorted(documented - every)
    # The conventional table is the conventional plant's.
    assert fmu_parameter_column("### Parameters") <= parameter_names("ConventionalDynamicPlant")
