"""The FMI 3.0 descriptions that fmu-pack writes from each model's one XML
(target/fmi3-descriptions/<modelIdentifier>.xml, model_description::fmi3) read by fmpy, which
did not write them: valid under the FMI 3.0 schema and fmpy's own rules (variable names, model
structure), and naming the same variables as the FMI 2.0 description packed in the same FMU,
with the same types, causalities, variabilities, initial, units, start values, ranges and
dependencies, value references mapped by the documented rule (docs/fmi.md, "FMI 3.0")."""
import pathlib

import pytest
from fmpy import read_model_description
from fmpy.model_description import ValidationError

from conftest import FMU_DIR, ROOT

DESCRIPTIONS = ROOT / "target" / "fmi3-descriptions"
TYPE = {"Real": ("Float64", 0), "Integer": ("Int32", 10000), "Boolean": ("Boolean", 20000),
        "String": ("String", 30000)}
TIME_VR = 40000


def fmi3(name):
    path = DESCRIPTIONS / f"{name}.xml"
    assert path.exists(), f"{path} is missing: run `cargo run --release -p fmu-pack` first"
    return str(path)


@pytest.mark.parametrize("name", ["RigidFlexibleArm", "ExactArm", "IFNTSMC", "RigProxy"])
def test_the_fmi3_description_is_valid_and_names_what_the_fmi2_one_names(name):
    md3 = read_model_description(fmi3(name), validate=True, validate_variable_names=True,
                                 validate_model_structure=True)
    md2 = read_model_description(str(FMU_DIR / f"{name}.fmu"), validate=True)
    assert md3.fmiVersion == "3.0"
    assert md3.instantiationToken == md2.guid
    assert md3.coSimulation.modelIdentifier == md2.coSimulation.modelIdentifier
    assert md3.coSimulation.canGetAndSetFMUstate == md2.coSimulation.canGetAndSetFMUstate
    assert md3.defaultExperiment.stepSize == md2.defaultExperiment.stepSize
    assert [u.name for u in md3.unitDefinitions] == [u.name for u in md2.unitDefinitions]

    (time,) = [v for v in md3.modelVariables if v.causality == "independent"]
    assert (time.name, time.type, time.valueReference, time.start) == ("time", "Float64", TIME_VR, None)
    v3 = {v.name: v for v in md3.modelVariables if v.causality != "independent"}
    assert list(v3) == [v.name for v in md2.modelVariables]
    for v2 in md2.modelVariables:
        v = v3[v2.name]
        ty, offset = TYPE[v2.type]
        assert (v.type, v.valueReference) == (ty, v2.valueReference + offset), v2.name
        for attr in ("causality", "variability", "initial", "unit", "min", "max", "nominal",
                     "description"):
            assert getattr(v, attr) == getattr(v2, attr), (v2.name, attr)
        assert v.start == v2.start, (v2.name, v.start, v2.start)

    def structure(unknowns):
        return [(u.variable.name, None if u.dependencies is None else [d.name for d in u.dependencies])
                for u in unknowns]

    assert structure(md3.outputs) == structure(md2.outputs)
    assert structure(md3.initialUnknowns) == structure(md2.initialUnknowns)


def test_fmpy_refuses_a_broken_fmi3_description(tmp_path):
    """The validation above can fail: a value reference used twice is refused."""
    text = pathlib.Path(fmi3("RigidFlexibleArm")).read_text()
    broken = tmp_path / "broken.xml"
    broken.write_text(text.replace(f'valueReference="{TIME_VR}"', 'valueReference="0"', 1))
    with pytest.raises(ValidationError):
        read_model_description(str(broken), validate=True)
