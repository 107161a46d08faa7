#!/usr/bin/env python3
"""Writes modelDescription/RigProxy.xml from modelDescription/RigidFlexibleArm.xml: the same
variables (names, value references, types, units, causalities, start values, structure), so
that a system swaps the plant for the proxy by changing one component's source, plus the
proxy's own parameters (rig_*), appended after the plant's variables so that every index of
the model structure stays valid. A parameter the plant declares tunable stays tunable: the
proxy sends a change to the rig with DCP's DAT_parameter (docs/dcp.md, "Tunable parameters").
What the plant offers for FMI 2.0 Model
Exchange is left out (the ModelExchange element, the der(...) variables of its continuous states,
ModelStructure/Derivatives and the derivatives' InitialUnknowns): a rig cannot hand its states to
an importer's solver, so the proxy is Co-Simulation only. The test
fmus/rig-proxy/tests/interface.rs fails when the two files drift apart; rerun this script after
changing the plant's XML."""
import pathlib
import re
import sys

root = pathlib.Path(__file__).resolve().parent.parent
plant = (root / "modelDescription" / "RigidFlexibleArm.xml").read_text()

head_comment = """<!-- RigProxy.fmu: the plant's interface (generated from RigidFlexibleArm.xml by
     scripts/gen-rigproxy-xml.py; do not edit the plant's part by hand) in front of a DCP slave:
     the rig, or the rig emulator. Each doStep is one DCP step (NRT: lock-step; SRT: paced to wall
     time). Which variable goes where is decided by name against the slave's description (.dcpx):
     docs/dcp.md, "RigProxy.fmu". -->"""

x = re.sub(r"<!--.*?-->", head_comment, plant, count=1, flags=re.S)
# Co-Simulation only: the plant's Model Exchange part goes (the derivatives are the plant's last
# variables, so every other index stays valid).
names = re.findall(r'<ScalarVariable name="([^"]*)"', plant)
derivative_indices = [i + 1 for i, n in enumerate(names) if n.startswith("der(")]
assert derivative_indices == list(range(len(names) - len(derivative_indices) + 1, len(names) + 1))
x = re.sub(r"<ModelExchange [^>]*/>\n", "", x, count=1)
x = re.sub(r'  <ScalarVariable name="der\([^"]*\)".*?</ScalarVariable>\n', "", x, flags=re.S)
x = re.sub(r"  <Derivatives>.*?</Derivatives>\n", "", x, count=1, flags=re.S)
for i in derivative_indices:
    x = x.replace(f'    <Unknown index="{i}"/>\n', "", 1)
x = x.replace('modelName="RigidFlexibleArm"', 'modelName="RigProxy"')
x = x.replace('modelIdentifier="RigidFlexibleArm"', 'modelIdentifier="RigProxy"')
x = re.sub(r'guid="\{[^}]*\}"', 'guid="{4f0b6c2e-91d3-4a7e-b5c8-2d6e1f9a0b37}"', x, count=1)
x = re.sub(r'description="Planar[^"]*"',
           'description="Hardware proxy: the RigidFlexibleArm interface, forwarded to a DCP 1.0 slave over UDP/IPv4 (the rig or the rig emulator)"',
           x, count=1)
x = x.replace('canGetAndSetFMUstate="true" canSerializeFMUstate="true"',
              'canGetAndSetFMUstate="false" canSerializeFMUstate="false"')
x = x.replace('generationTool="hand-written, checked by fmi2-codegen"',
              'generationTool="scripts/gen-rigproxy-xml.py, checked by fmi2-codegen"')
x = x.replace('<Category name="logCalls"', '<Category name="logRig" description="the DCP link: connection, configuration, faults, counters"/>\n  <Category name="logCalls"', 1)

proxy_vars = """  <ScalarVariable name="rig_host" valueReference="0" description="IPv4 address of the DCP slave (the rig or the emulator)" causality="parameter" variability="fixed" initial="exact">
    <String start="127.0.0.1"/>
  </ScalarVariable>
  <ScalarVariable name="rig_port" valueReference="10" description="UDP control port of the DCP slave; 0 takes the Control port of the slave description" causality="parameter" variability="fixed" initial="exact">
    <Integer min="0" max="65535" start="0"/>
  </ScalarVariable>
  <ScalarVariable name="rig_mode" valueReference="11" description="DCP operating mode: 2 = NRT (lock-step, one STC_do_step per doStep, deterministic), 1 = SRT (the slave on its own clock, doStep paced to wall time)" causality="parameter" variability="fixed" initial="exact">
    <Integer min="1" max="2" start="2"/>
  </ScalarVariable>
  <ScalarVariable name="rig_description" valueReference="1" description="path of the slave's .dcpx; empty: the project's rig description (resources/RigidFlexibleArmRig.dcpx, also built in)" causality="parameter" variability="fixed" initial="exact">
    <String start=""/>
  </ScalarVariable>
  <ScalarVariable name="rig_key" valueReference="2" description="pre-shared key of the authenticated mode (an extension outside DCP 1.0: an HMAC-SHA256 tag and a replay counter on every datagram), 32 or more hexadecimal digits; empty: plain DCP 1.0" causality="parameter" variability="fixed" initial="exact">
    <String start=""/>
  </ScalarVariable>
  <ScalarVariable name="rig_reply_timeout" valueReference="200" description="wait for one answer before the same request is sent again" causality="parameter" variability="fixed" initial="exact">
    <Real unit="s" min="0.0001" max="10.0" start="0.05"/>
  </ScalarVariable>
  <ScalarVariable name="rig_retries" valueReference="12" description="resends of one request before the rig counts as gone (doStep returns fmi2Error)" causality="parameter" variability="fixed" initial="exact">
    <Integer min="0" max="1000" start="10"/>
  </ScalarVariable>
  <ScalarVariable name="rig_heartbeat_period" valueReference="201" description="interval of the INF_state heartbeats, sent from STC_register to STC_deregister whatever else is sent (while the importer steps and while it pauses); 0: half the slave's MaximumPeriodicInterval" causality="parameter" variability="fixed" initial="exact">
    <Real unit="s" min="0.0" max="10.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="rig_slave_id" valueReference="13" description="the DCP id given to the slave in STC_register: sent as receiver in every request, and only answers with this sender are taken" causality="parameter" variability="fixed" initial="exact">
    <Integer min="0" max="255" start="1"/>
  </ScalarVariable>
  <ScalarVariable name="rig_allow_separate_data_port" valueReference="10" description="NRT with a slave whose description offers inputs only on ports other than its Control port: DCP 1.0 gives no order between datagrams to two sockets, so a step may run on the previous step's inputs; false (default): refused at connection, true: accepted" causality="parameter" variability="fixed" initial="exact">
    <Boolean start="false"/>
  </ScalarVariable>
</ModelVariables>"""
x = x.replace("</ModelVariables>", proxy_vars, 1)
out = root / "modelDescription" / "RigProxy.xml"
if len(sys.argv) > 1 and sys.argv[1] == "--check":
    sys.exit(0 if out.read_text() == x else 1)
out.write_text(x)
