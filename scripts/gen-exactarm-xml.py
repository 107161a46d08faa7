#!/usr/bin/env python3
"""Writes modelDescription/ExactArm.xml from modelDescription/RigidFlexibleArm.xml: the plant's
interface (names, value references, types, units, causalities, structure), so that a system swaps
the assumed-modes plant for the exact one by changing one component's source; the descriptions
of what means something else here rewritten (the modal coordinates are projections, n_modes the
resolution, the validity outputs); the exact plant's own parameters (n_nodes, damping_law)
appended after the plant's variables so that every index of the model structure stays valid.
Model Exchange as the plant, with the shape functions' coefficients a_k in place of its q_k as
states.
fmus/exact-arm/tests/interface.rs fails when the two files drift apart; rerun this script after
changing the plant's XML. Physics: docs/exact-model.md."""
import pathlib
import re

root = pathlib.Path(__file__).resolve().parent.parent
plant = (root / "modelDescription" / "RigidFlexibleArm.xml").read_text()

head_comment = """<!-- ExactArm.fmu: the arm with link 2 geometrically exact (an inextensible elastica of any
     deflection; docs/exact-model.md) behind the plant's interface. Generated from
     RigidFlexibleArm.xml by scripts/gen-exactarm-xml.py: do not edit by hand. -->"""

x = re.sub(r"<!--.*?-->", head_comment, plant, count=1, flags=re.S)
names = re.findall(r'<ScalarVariable name="([^"]*)"', plant)
index = {n: i + 1 for i, n in enumerate(names)}
# Model Exchange: the states are theta1, theta2, a1..a6 (the shape functions' coefficients, new
# local variables appended after the plant's), their rates, work_input and energy_dissipated;
# the plant's der(q_k), der(dq_k) become der(a_k), der(da_k), every reference to q_k / dq_k in
# ModelStructure/Derivatives a reference to a_k / da_k.
state_index = {}
for k in range(1, 7):
    state_index[index[f"q{k}"]] = len(names) + k
    state_index[index[f"dq{k}"]] = len(names) + 6 + k
for k in range(1, 7):
    for old_name, new_name, state in [(f"q{k}", f"a{k}", f"a{k}"), (f"dq{k}", f"da{k}", f"da{k}")]:
        pattern = rf'<ScalarVariable name="der\({old_name}\)" (valueReference="\d+") description="[^"]*"(.*?)derivative="\d+"'
        text = (f"time derivative of {state} (a Model Exchange state derivative; equals da{k})" if state.startswith("a")
                else f"time derivative of {state}: the acceleration of shape function {k} the equations of motion give (a Model Exchange state derivative)")
        x, count = re.subn(pattern, lambda m: f'<ScalarVariable name="der({new_name})" {m.group(1)} description="{text}"{m.group(2)}derivative="{state_index[index[old_name]]}"',
                           x, count=1, flags=re.S)
        assert count == 1, old_name
derivatives = re.search(r"<Derivatives>.*?</Derivatives>", x, flags=re.S)


def remap(match):
    deps = sorted(state_index.get(int(d), int(d)) for d in match.group(2).split())
    return f'<Unknown index="{match.group(1)}" dependencies="{" ".join(map(str, deps))}"/>'


block = re.sub(r'<Unknown index="(\d+)" dependencies="([^"]*)"/>', remap, derivatives.group(0))
x = x[:derivatives.start()] + block + x[derivatives.end():]
x = x.replace('modelName="RigidFlexibleArm"', 'modelName="ExactArm"')
x = x.replace('modelIdentifier="RigidFlexibleArm"', 'modelIdentifier="ExactArm"')
x = re.sub(r'guid="\{[^}]*\}"', 'guid="{9d3c71a4-5b2e-4f08-a6d1-e07c2b8f4a15}"', x, count=1)
x = re.sub(r'description="Planar[^"]*"',
           'description="Planar two-link rigid-flexible manipulator with link 2 geometrically exact: an inextensible Euler-Bernoulli elastica of any deflection, its angle field a Ritz sum of the clamped-mass modes slopes. Default parameters: set A (De Luca and Siciliano 1991, link 1 rigid)."',
           x, count=1)
x = x.replace('generationTool="hand-written, checked by fmi2-codegen"',
              'generationTool="scripts/gen-exactarm-xml.py, checked by fmi2-codegen"')


def describe(name, text):
    """Replaces the description of variable `name`."""
    global x
    pattern = rf'(<ScalarVariable name="{re.escape(name)}" valueReference="\d+" description=")[^"]*"'
    x, count = re.subn(pattern, lambda m: m.group(1) + text + '"', x, count=1)
    assert count == 1, name


def start(name, value):
    global x
    pattern = rf'(<ScalarVariable name="{re.escape(name)}" .*?start=")[^"]*"'
    x, count = re.subn(pattern, lambda m: m.group(1) + value + '"', x, count=1, flags=re.S)
    assert count == 1, name


for k in range(1, 7):
    describe(f"q{k}", f"projection of the deflection on clamped-mass mode {k}, weighted by the mass (int rho phi_{k} y + m_tip phi_{k}(L2) y(L2) + J_tip phi_{k}'(L2) psi(L2), over m_{k}); the modal coordinate in the small-deflection limit (0 when n_modes &lt; {k})")
    describe(f"dq{k}", f"rate of q{k}")
    describe(f"q{k}_0", f"initial coefficient a_{k} of shape function {k} (the slope of mode {k}) in the angle field of link 2; q{k} in the small-deflection limit (must be 0 when n_modes &lt; {k})")
    describe(f"dq{k}_0", f"initial rate of a_{k} (must be 0 when n_modes &lt; {k})")
    describe(f"f{k}", f"natural frequency of clamped-mass mode {k}: the clamped link's linearisation")
describe("w_tip", "transverse deflection of the tip in the frame of the clamped tangent (exact: the tip's coordinate normal to that tangent)")
describe("x_tip", "tip position x, the bent link's axial shortening included")
describe("y_tip", "tip position y, the bent link's axial shortening included")
describe("strain1", "bending strain at gauge 1: (thickness/2) times the exact curvature dpsi/ds at arc length gauge1_x")
describe("strain2", "bending strain at gauge 2: (thickness/2) times the exact curvature dpsi/ds at arc length gauge2_x")
describe("energy", "total mechanical energy H = T + 1/2 int EI psi'^2 ds")
describe("n_modes", "shape functions of link 2's angle field (1 to 6): the resolution; 3 is within 0.01 % of peak w_tip of a converged solution on the paper's runs (docs/exact-model.md)")
start("n_modes", "3")
describe("max_substeps", "most RK6 sub-steps one doStep may take (a longer communication step is an error naming the count it would need)")
describe("omega_soft", "no centrifugal softening: the exact kinematics stiffen a spinning link; reads 1.7976931348623157e308, the largest finite double")
describe("omega_ratio", "|dtheta1 + dtheta2| / omega_soft: always 0 (no softening limit)")
describe("deflection_ratio", "|w_tip| / (deflection_limit * L2): how far the run goes past the assumed-modes models' small-deflection bound (no limit of this plant)")
describe("validity_warning", "latched: the run has left this plant's validity domain; never: the elastica holds at any deflection up to the half turn past which a step fails")
describe("softening_exceeded", "always false: no softening limit")
describe("deflection_exceeded", "latched: |w_tip| reached deflection_limit * L2, the assumed-modes models' small-deflection bound (information: no limit of this plant)")
describe("deflection_limit", "the assumed-modes models' small-deflection bound as a fraction of L2, for deflection_ratio and deflection_exceeded")
describe("geometric_stiffening", "always true: the exact kinematics include every geometric effect; false is refused (the paper's model is RigidFlexibleArm.fmu)")
describe("validity_returns_warning", "kept for the plant's interface: this plant has no validity limit, so no step returns fmi2Warning whatever its value")
start("geometric_stiffening", "true")
describe("alpha_star", "L2 / (phi(L2)^T Mqq^-1 v) of the linearisation: output redefinition with alpha below it keeps the small-deflection zero dynamics stable")

# The projections couple every shape function (the centreline is nonlinear in the a_k): q_i
# depends on every q_k_0, dq_i on every q_k_0 and dq_k_0.
q0 = [index[f"q{k}_0"] for k in range(1, 7)]
dq0 = [index[f"dq{k}_0"] for k in range(1, 7)]
initial = re.search(r"<InitialUnknowns>.*?</InitialUnknowns>", x, flags=re.S)
block = initial.group(0)
for k in range(1, 7):
    for name, deps in [(f"q{k}", q0), (f"dq{k}", sorted(q0 + dq0))]:
        block, count = re.subn(rf'<Unknown index="{index[name]}" dependencies="[^"]*"/>',
                               f'<Unknown index="{index[name]}" dependencies="{" ".join(map(str, deps))}"/>', block)
        assert count == 1, name
x = x[:initial.start()] + block + x[initial.end():]

states = "".join(
    f"""  <ScalarVariable name="a{k}" valueReference="{399 + k}" description="coefficient of shape function {k} (the slope of clamped-mass mode {k}) in the angle field of link 2: a Model Exchange state (0 when n_modes &lt; {k})" causality="local" variability="continuous" initial="calculated">
    <Real unit="m"/>
  </ScalarVariable>
""" for k in range(1, 7)) + "".join(
    f"""  <ScalarVariable name="da{k}" valueReference="{405 + k}" description="rate of a{k}: a Model Exchange state (0 when n_modes &lt; {k})" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s"/>
  </ScalarVariable>
""" for k in range(1, 7))
# the new states are initial unknowns, each set by its own start parameter
unknowns = "".join(f'    <Unknown index="{len(names) + k}" dependencies="{index[f"q{k}_0"]}"/>\n' for k in range(1, 7)) + \
    "".join(f'    <Unknown index="{len(names) + 6 + k}" dependencies="{index[f"dq{k}_0"]}"/>\n' for k in range(1, 7))
x = x.replace("  </InitialUnknowns>", unknowns + "  </InitialUnknowns>", 1)
own = states + """  <ScalarVariable name="n_nodes" valueReference="2" description="Gauss-Legendre nodes over link 2 for the centreline integrals (4 to 24); 8 integrates 3 shape functions to 1e-7 of peak w_tip" causality="parameter" variability="fixed" initial="exact">
    <Integer min="4" max="24" start="8"/>
  </ScalarVariable>
  <ScalarVariable name="damping_law" valueReference="3" description="structural damping of link 2: 0 modal (2 zeta_i omega_i m_i on the curvature field's modal components, as the assumed-modes plant), 1 Kelvin-Voigt on the curvature rate (eta = 2 zeta1 / omega_1; mode i then has zeta1 omega_i / omega_1)" causality="parameter" variability="fixed" initial="exact">
    <Integer min="0" max="1" start="0"/>
  </ScalarVariable>
"""
x = x.replace("</ModelVariables>", own + "</ModelVariables>", 1)
(root / "modelDescription" / "ExactArm.xml").write_text(x)
print("wrote modelDescription/ExactArm.xml")
