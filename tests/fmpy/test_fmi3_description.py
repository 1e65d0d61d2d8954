"""The FMI 3.0 archive's description and terminals, read by FMPy: schema-valid, and the same
variables as the FMI 2.0 archive's (one table behind both).

The FMI 3.0 FMU is target/fmu/HydraulicTensioner-fmi3.fmu, which fmu-pack writes next to the
FMI 2.0 one (override: HYDRAULIC_TENSIONER_FMU3; its default follows HYDRAULIC_TENSIONER_FMU).
Cheap: no simulation, about a second in all.
"""

import os
import zipfile
from pathlib import Path

import fmpy
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu
from lxml import etree

# FMI 2.0 type names and their FMI 3.0 counterparts for this model's variables.
TYPES = {"Real": "Float64", "Boolean": "Boolean"}
# What each variable must agree on between the two descriptions.
ATTRIBUTES = ("valueReference", "causality", "variability", "initial", "unit",
              "displayUnit", "start", "min", "max", "description")


@pytest.fixture(scope="module")
def fmu3(fmu) -> str:
    default = Path(fmu).with_name(Path(fmu).stem + "-fmi3.fmu")
    path = Path(os.environ.get("HYDRAULIC_TENSIONER_FMU3", default))
    if not path.is_file():
        pytest.fail(f"{path} not found: run `cargo run -p fmu-pack` first")
    return str(path)


def test_fmpy_validates_the_fmi3_fmu(fmu3):
    assert validate_fmu(fmu3) == []


def test_fmi3_variables_are_the_fmi2_ones(fmu, fmu3):
    md2 = read_model_description(fmu)
    md3 = read_model_description(fmu3)
    assert md3.fmiVersion == "3.0"
    assert md3.instantiationToken == md2.guid
    assert md3.coSimulation.modelIdentifier == md2.coSimulation.modelIdentifier
    assert md3.modelExchange.modelIdentifier == md2.modelExchange.modelIdentifier

    # FMI 3.0's one independent variable first, then FMI 2.0's variables in their order.
    time, rest = md3.modelVariables[0], md3.modelVariables[1:]
    assert (time.name, time.causality, time.valueReference) == ("time", "independent", 0)
    assert [v.name for v in rest] == [v.name for v in md2.modelVariables]
    for v2, v3 in zip(md2.modelVariables, rest):
        assert v3.type == TYPES[v2.type], v2.name
        for a in ATTRIBUTES:
            assert getattr(v3, a) == getattr(v2, a), f"{v2.name}.{a}"
        # FMI 2.0 names a derivative's state by index, FMI 3.0 by value reference: FMPy
        # resolves both to the variable.
        if v2.derivative is not None:
            assert v3.derivative.name == v2.derivative.name

    assert [u.variable.name for u in md3.outputs] == [u.variable.name for u in md2.outputs]
    assert [u.variable.name for u in md3.derivatives] == \
        [u.variable.name for u in md2.derivatives]
    assert [u.variable.name for u in md3.initialUnknowns] == \
        [u.variable.name for u in md2.initialUnknowns]
    assert [u.variable.name for u in md3.eventIndicators] == \
        ["checkValve.seatIndicator", "checkValve.stopIndicator"]
    assert md3.numberOfEventIndicators == md2.numberOfEventIndicators


def test_terminals_are_schema_valid_and_name_real_variables(fmu3):
    xsd = Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3TerminalsAndIcons.xsd"
    schema = etree.XMLSchema(etree.parse(str(xsd)))
    with zipfile.ZipFile(fmu3) as z:
        doc = etree.fromstring(z.read("terminalsAndIcons/terminalsAndIcons.xml"))
    assert schema.validate(doc), schema.error_log
    names = {v.name for v in read_model_description(fmu3).modelVariables}
    terminals = doc.findall("Terminals/Terminal")
    assert [t.get("name") for t in terminals] == ["plunger", "plungerForceDriven"]
    for t in terminals:
        members = {m.get("memberName"): m for m in t.findall("TerminalMemberVariable")}
        assert sorted(members) == ["f", "s", "v"], t.get("name")
        for m in members.values():
            assert m.get("variableName") in names, m.get("variableName")
        assert members["f"].get("variableKind") == "inflow"


def test_both_archives_carry_the_same_binary(fmu, fmu3):
    with zipfile.ZipFile(fmu) as z2, zipfile.ZipFile(fmu3) as z3:
        so2 = z2.read("binaries/linux64/HydraulicTensioner.so")
        so3 = z3.read("binaries/x86_64-linux/HydraulicTensioner.so")
        assert so2 == so3
        dll = "binaries/win64/HydraulicTensioner.dll"
        if dll in z2.namelist():
            assert z3.read("binaries/x86_64-windows/HydraulicTensioner.dll") == z2.read(dll)
        assert not any(n.startswith(("binaries/linux64", "binaries/win64"))
                       for n in z3.namelist())
