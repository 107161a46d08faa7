<?xml version="1.0" encoding="UTF-8"?>
<!-- RigProxy.fmu: the plant's interface (generated from RigidFlexibleArm.xml by
     scripts/gen-rigproxy-xml.py; do not edit the plant's part by hand) in front of a DCP slave:
     the rig, or the rig emulator. Each doStep is one DCP step (NRT: lock-step; SRT: paced to wall
     time). Which variable goes where is decided by name against the slave's description (.dcpx):
     docs/dcp.md, "RigProxy.fmu". -->
<fmiModelDescription fmiVersion="2.0" modelName="RigProxy" guid="{4f0b6c2e-91d3-4a7e-b5c8-2d6e1f9a0b37}"
  description="Hardware proxy: the RigidFlexibleArm interface, forwarded to a DCP 1.0 slave over UDP/IPv4 (the rig or the rig emulator)"
  author="rigid-flexible arm co-simulation project" version="0.1.0" generationTool="scripts/gen-rigproxy-xml.py, checked by fmi2-codegen" variableNamingConvention="flat" numberOfEventIndicators="0">
<CoSimulation modelIdentifier="RigProxy" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>
<UnitDefinitions>
  <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
  <Unit name="rad"><BaseUnit rad="1"/></Unit>
  <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
  <Unit name="m"><BaseUnit m="1"/></Unit>
  <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
  <Unit name="J"><BaseUnit kg="1" m="2" s="-2"/></Unit>
  <Unit name="Hz"><BaseUnit s="-1"/></Unit>
  <Unit name="kg"><BaseUnit kg="1"/></Unit>
  <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
  <Unit name="kg/m"><BaseUnit kg="1" m="-1"/></Unit>
  <Unit name="N.m2"><BaseUnit kg="1" m="3" s="-2"/></Unit>
  <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
  <Unit name="s"><BaseUnit s="1"/></Unit>
  <Unit name="rad/s2"><BaseUnit rad="1" s="-2"/></Unit>
  <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
  <Unit name="W"><BaseUnit kg="1" m="2" s="-3"/></Unit>
</UnitDefinitions>
<LogCategories>
  <Category name="logStatusError" description="errors: always reported"/>
  <Category name="logStatusWarning" description="warnings"/>
  <Category name="logValidity" description="the run enters or leaves the model's validity domain"/>
  <Category name="logRig" description="the DCP link: connection, configuration, faults, counters"/>
  <Category name="logCalls" description="every FMI call (debug)"/>
</LogCategories>
<DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.002"/>
<ModelVariables>
  <ScalarVariable name="u1" valueReference="0" description="joint 1 motor torque" causality="input" variability="continuous">
    <Real unit="N.m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="u2" valueReference="1" description="joint 2 motor torque" causality="input" variability="continuous">
    <Real unit="N.m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="d1" valueReference="2" description="external disturbance torque on joint 1" causality="input" variability="continuous">
    <Real unit="N.m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="d2" valueReference="3" description="external disturbance torque on joint 2" causality="input" variability="continuous">
    <Real unit="N.m" min="-1000000000.0" max="1000000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="theta1" valueReference="10" description="angle of link 1 from the x axis" causality="output" variability="continuous">
    <Real unit="rad"/>
  </ScalarVariable>
  <ScalarVariable name="theta2" valueReference="11" description="angle of the clamped tangent of link 2 relative to link 1" causality="output" variability="continuous">
    <Real unit="rad"/>
  </ScalarVariable>
  <ScalarVariable name="dtheta1" valueReference="12" description="rate of theta1" causality="output" variability="continuous">
    <Real unit="rad/s"/>
  </ScalarVariable>
  <ScalarVariable name="dtheta2" valueReference="13" description="rate of theta2" causality="output" variability="continuous">
    <Real unit="rad/s"/>
  </ScalarVariable>
  <ScalarVariable name="q1" valueReference="14" description="modal coordinate 1 (modes normalised to modal mass rho*L2)" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="q2" valueReference="15" description="modal coordinate 2 (0 when n_modes &lt; 2)" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="dq1" valueReference="16" description="rate of q1" causality="output" variability="continuous">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="dq2" valueReference="17" description="rate of q2" causality="output" variability="continuous">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="w_tip" valueReference="18" description="transverse tip deflection w(L2) of link 2 in its own frame" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="x_tip" valueReference="19" description="tip x position in the plane (with geometric_stiffening, the axial shortening -1/2 int w'^2 dx of the bent link included)" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="y_tip" valueReference="20" description="tip y position in the plane (with geometric_stiffening, the axial shortening of the bent link included)" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="y1" valueReference="21" description="redefined output y1 = theta1 (paper eq. 4)" causality="output" variability="continuous">
    <Real unit="rad"/>
  </ScalarVariable>
  <ScalarVariable name="y2" valueReference="22" description="redefined output y2 = theta2 + alpha/L2 * w(L2) (paper eqs. 4-6)" causality="output" variability="continuous">
    <Real unit="rad"/>
  </ScalarVariable>
  <ScalarVariable name="energy" valueReference="23" description="total energy H = kinetic + elastic" causality="output" variability="continuous">
    <Real unit="J"/>
  </ScalarVariable>
  <ScalarVariable name="strain1" valueReference="24" description="bending strain (thickness/2) w''(gauge1_x)" causality="output" variability="continuous">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="strain2" valueReference="25" description="bending strain (thickness/2) w''(gauge2_x)" causality="output" variability="continuous">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="work_input" valueReference="26" description="integral of dtheta^T (u + d) since initialisation" causality="output" variability="continuous">
    <Real unit="J"/>
  </ScalarVariable>
  <ScalarVariable name="energy_dissipated" valueReference="27" description="integral of joint and structural damping power since initialisation" causality="output" variability="continuous">
    <Real unit="J"/>
  </ScalarVariable>
  <ScalarVariable name="omega_ratio" valueReference="28" description="|dtheta1 + dtheta2| / omega_soft: at or above 1 the model leaves its validity domain" causality="output" variability="continuous">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="deflection_ratio" valueReference="29" description="|w_tip| / (deflection_limit * L2): at or above 1 the model leaves its validity domain" causality="output" variability="continuous">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="f1" valueReference="50" description="natural frequency of clamped-mass mode 1" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="Hz"/>
  </ScalarVariable>
  <ScalarVariable name="f2" valueReference="51" description="natural frequency of clamped-mass mode 2" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="Hz"/>
  </ScalarVariable>
  <ScalarVariable name="omega_soft" valueReference="52" description="link-2 rate at which K - Omega^2 Mb (with stiffening K - Omega^2 (Mb - Kg)) stops being positive definite (centrifugal softening); with stiffening there is none and it reads 1.7976931348623157e308, the largest finite double" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="rad/s"/>
  </ScalarVariable>
  <ScalarVariable name="alpha_star" valueReference="53" description="stability bound of the output-redefinition parameter for this model (docs/model.md)" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="L1" valueReference="100" description="length of rigid link 1" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="0.001" max="100.0" start="0.5"/>
  </ScalarVariable>
  <ScalarVariable name="L2" valueReference="101" description="length of flexible link 2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="0.001" max="100.0" start="0.5"/>
  </ScalarVariable>
  <ScalarVariable name="J1" valueReference="102" description="inertia of hub 1 plus link 1 about joint 1" causality="parameter" variability="fixed" initial="exact">
    <Real unit="kg.m2" min="0.0" max="1000000.0" start="0.10833333333333334"/>
  </ScalarVariable>
  <ScalarVariable name="m_hub" valueReference="103" description="hub mass at joint 2 (paper m1)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="kg" min="0.0" max="1000000.0" start="1.0"/>
  </ScalarVariable>
  <ScalarVariable name="J_hub" valueReference="104" description="hub inertia at joint 2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="kg.m2" min="0.0" max="1000000.0" start="0.1"/>
  </ScalarVariable>
  <ScalarVariable name="rho" valueReference="105" description="linear density of link 2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="kg/m" min="0.000001" max="1000000.0" start="0.2"/>
  </ScalarVariable>
  <ScalarVariable name="EI" valueReference="106" description="bending stiffness of link 2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N.m2" min="0.000001" max="1000000000.0" start="1.0"/>
  </ScalarVariable>
  <ScalarVariable name="m_tip" valueReference="107" description="tip mass (paper m2)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="kg" min="0.0" max="1000000.0" start="0.1"/>
  </ScalarVariable>
  <ScalarVariable name="J_tip" valueReference="108" description="tip inertia" causality="parameter" variability="fixed" initial="exact">
    <Real unit="kg.m2" min="0.0" max="1000000.0" start="0.0005"/>
  </ScalarVariable>
  <ScalarVariable name="zeta1" valueReference="109" description="structural damping ratio of mode 1" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.0" max="10.0" start="0.02"/>
  </ScalarVariable>
  <ScalarVariable name="zeta2" valueReference="110" description="structural damping ratio of mode 2" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.0" max="10.0" start="0.02"/>
  </ScalarVariable>
  <ScalarVariable name="mu1" valueReference="111" description="viscous damping of joint 1" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N.m.s/rad" min="0.0" max="1000000.0" start="0.01"/>
  </ScalarVariable>
  <ScalarVariable name="mu2" valueReference="112" description="viscous damping of joint 2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N.m.s/rad" min="0.0" max="1000000.0" start="0.01"/>
  </ScalarVariable>
  <ScalarVariable name="alpha" valueReference="113" description="output-redefinition parameter of y2 (tunable)" causality="parameter" variability="tunable" initial="exact">
    <Real min="-1.0" max="1.0" start="0.7"/>
  </ScalarVariable>
  <ScalarVariable name="thickness" valueReference="114" description="thickness of link 2 for the strain outputs" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="0.0" max="1.0" start="0.0015"/>
  </ScalarVariable>
  <ScalarVariable name="gauge1_x" valueReference="115" description="position of strain gauge 1 along link 2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="0.0" max="100.0" start="0.02"/>
  </ScalarVariable>
  <ScalarVariable name="gauge2_x" valueReference="116" description="position of strain gauge 2 along link 2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="0.0" max="100.0" start="0.25"/>
  </ScalarVariable>
  <ScalarVariable name="theta1_0" valueReference="117" description="initial theta1" causality="parameter" variability="fixed" initial="exact">
    <Real unit="rad" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="theta2_0" valueReference="118" description="initial theta2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="rad" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dtheta1_0" valueReference="119" description="initial dtheta1" causality="parameter" variability="fixed" initial="exact">
    <Real unit="rad/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dtheta2_0" valueReference="120" description="initial dtheta2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="rad/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="q1_0" valueReference="121" description="initial q1" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="q2_0" valueReference="122" description="initial q2 (must be 0 when n_modes &lt; 2)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dq1_0" valueReference="123" description="initial dq1" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dq2_0" valueReference="124" description="initial dq2 (must be 0 when n_modes &lt; 2)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="max_internal_step" valueReference="125" description="largest RK6 sub-step inside doStep (each communication step is split evenly)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="s" min="0.0000001" max="1.0" start="0.001"/>
  </ScalarVariable>
  <ScalarVariable name="deflection_limit" valueReference="126" description="validity bound of |w_tip| as a fraction of L2" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.000001" max="10.0" start="0.1"/>
  </ScalarVariable>
  <ScalarVariable name="validity_hold_time" valueReference="127" description="a validity limit crossed again within this time of the last crossing belongs to the same episode (reported once)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="s" min="0.0" max="1000000.0" start="0.5"/>
  </ScalarVariable>
  <ScalarVariable name="min_internal_step" valueReference="128" description="smallest RK6 sub-step doStep accepts: a beam so stiff that the accuracy bound 0.2 / omega_max falls below it is an error, not an endless step" causality="parameter" variability="fixed" initial="exact">
    <Real unit="s" min="0.000000000001" max="1.0" start="0.0000001"/>
  </ScalarVariable>
  <ScalarVariable name="n_modes" valueReference="0" description="number of assumed modes of link 2 (1 to 6; 2 is the paper's model)" causality="parameter" variability="fixed" initial="exact">
    <Integer min="1" max="6" start="2"/>
  </ScalarVariable>
  <ScalarVariable name="max_substeps" valueReference="1" description="most RK6 sub-steps one doStep may take (a longer communication step is an error naming the count it would need)" causality="parameter" variability="fixed" initial="exact">
    <Integer min="1" max="10000000" start="100000"/>
  </ScalarVariable>
  <ScalarVariable name="validity_warning" valueReference="0" description="latched: the run has left the model's validity domain (either reason below)" causality="output" variability="discrete">
    <Boolean/>
  </ScalarVariable>
  <ScalarVariable name="softening_exceeded" valueReference="1" description="latched: |dtheta1 + dtheta2| reached omega_soft" causality="output" variability="discrete">
    <Boolean/>
  </ScalarVariable>
  <ScalarVariable name="deflection_exceeded" valueReference="2" description="latched: |w_tip| reached deflection_limit * L2" causality="output" variability="discrete">
    <Boolean/>
  </ScalarVariable>
  <ScalarVariable name="q3" valueReference="30" description="modal coordinate 3 (0 when n_modes &lt; 3)" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="q4" valueReference="31" description="modal coordinate 4 (0 when n_modes &lt; 4)" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="q5" valueReference="32" description="modal coordinate 5 (0 when n_modes &lt; 5)" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="q6" valueReference="33" description="modal coordinate 6 (0 when n_modes &lt; 6)" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="dq3" valueReference="34" description="rate of q3" causality="output" variability="continuous">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="dq4" valueReference="35" description="rate of q4" causality="output" variability="continuous">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="dq5" valueReference="36" description="rate of q5" causality="output" variability="continuous">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="dq6" valueReference="37" description="rate of q6" causality="output" variability="continuous">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="f3" valueReference="54" description="natural frequency of clamped-mass mode 3" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="Hz"/>
  </ScalarVariable>
  <ScalarVariable name="f4" valueReference="55" description="natural frequency of clamped-mass mode 4" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="Hz"/>
  </ScalarVariable>
  <ScalarVariable name="f5" valueReference="56" description="natural frequency of clamped-mass mode 5" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="Hz"/>
  </ScalarVariable>
  <ScalarVariable name="f6" valueReference="57" description="natural frequency of clamped-mass mode 6" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="Hz"/>
  </ScalarVariable>
  <ScalarVariable name="zeta3" valueReference="129" description="structural damping ratio of mode 3" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.0" max="10.0" start="0.02"/>
  </ScalarVariable>
  <ScalarVariable name="zeta4" valueReference="130" description="structural damping ratio of mode 4" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.0" max="10.0" start="0.02"/>
  </ScalarVariable>
  <ScalarVariable name="zeta5" valueReference="131" description="structural damping ratio of mode 5" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.0" max="10.0" start="0.02"/>
  </ScalarVariable>
  <ScalarVariable name="zeta6" valueReference="132" description="structural damping ratio of mode 6" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.0" max="10.0" start="0.02"/>
  </ScalarVariable>
  <ScalarVariable name="q3_0" valueReference="133" description="initial q3 (must be 0 when n_modes &lt; 3)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="q4_0" valueReference="134" description="initial q4 (must be 0 when n_modes &lt; 4)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="q5_0" valueReference="135" description="initial q5 (must be 0 when n_modes &lt; 5)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="q6_0" valueReference="136" description="initial q6 (must be 0 when n_modes &lt; 6)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dq3_0" valueReference="137" description="initial dq3 (must be 0 when n_modes &lt; 3)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dq4_0" valueReference="138" description="initial dq4 (must be 0 when n_modes &lt; 4)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dq5_0" valueReference="139" description="initial dq5 (must be 0 when n_modes &lt; 5)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dq6_0" valueReference="140" description="initial dq6 (must be 0 when n_modes &lt; 6)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="geometric_stiffening" valueReference="3" description="keep the foreshortening of link 2 to second order in q: centrifugal stiffening (off: the paper's model, which softens above omega_soft)" causality="parameter" variability="fixed" initial="exact">
    <Boolean start="false"/>
  </ScalarVariable>
  <ScalarVariable name="validity_returns_warning" valueReference="4" description="true: a step in which the run leaves the validity domain returns fmi2Warning; false: fmi2OK with the same message logged (for importers that stop at the first warning, fmusim among them)" causality="parameter" variability="fixed" initial="exact">
    <Boolean start="true"/>
  </ScalarVariable>
  <ScalarVariable name="rig_host" valueReference="0" description="IPv4 address of the DCP slave (the rig or the emulator)" causality="parameter" variability="fixed" initial="exact">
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
</ModelVariables>
<ModelStructure>
  <Outputs>
    <Unknown index="5" dependencies=""/>
    <Unknown index="6" dependencies=""/>
    <Unknown index="7" dependencies=""/>
    <Unknown index="8" dependencies=""/>
    <Unknown index="9" dependencies=""/>
    <Unknown index="10" dependencies=""/>
    <Unknown index="11" dependencies=""/>
    <Unknown index="12" dependencies=""/>
    <Unknown index="13" dependencies=""/>
    <Unknown index="14" dependencies=""/>
    <Unknown index="15" dependencies=""/>
    <Unknown index="16" dependencies=""/>
    <Unknown index="17" dependencies=""/>
    <Unknown index="18" dependencies=""/>
    <Unknown index="19" dependencies=""/>
    <Unknown index="20" dependencies=""/>
    <Unknown index="21" dependencies=""/>
    <Unknown index="22" dependencies=""/>
    <Unknown index="23" dependencies=""/>
    <Unknown index="24" dependencies=""/>
    <Unknown index="60" dependencies=""/>
    <Unknown index="61" dependencies=""/>
    <Unknown index="62" dependencies=""/>
    <Unknown index="63" dependencies=""/>
    <Unknown index="64" dependencies=""/>
    <Unknown index="65" dependencies=""/>
    <Unknown index="66" dependencies=""/>
    <Unknown index="67" dependencies=""/>
    <Unknown index="68" dependencies=""/>
    <Unknown index="69" dependencies=""/>
    <Unknown index="70" dependencies=""/>
  </Outputs>
  <InitialUnknowns>
    <Unknown index="5" dependencies="46"/>
    <Unknown index="6" dependencies="47"/>
    <Unknown index="7" dependencies="48"/>
    <Unknown index="8" dependencies="49"/>
    <Unknown index="9" dependencies="50"/>
    <Unknown index="10" dependencies="51"/>
    <Unknown index="11" dependencies="52"/>
    <Unknown index="12" dependencies="53"/>
    <Unknown index="13" dependencies="30 34 36 37 50 51 58 79 80 81 82"/>
    <Unknown index="14" dependencies="29 30 34 36 37 46 47 50 51 58 79 80 81 82"/>
    <Unknown index="15" dependencies="29 30 34 36 37 46 47 50 51 58 79 80 81 82"/>
    <Unknown index="16" dependencies="46"/>
    <Unknown index="17" dependencies="30 34 36 37 42 47 50 51 58 79 80 81 82"/>
    <Unknown index="18" dependencies="29 30 31 32 33 34 35 36 37 47 48 49 50 51 52 53 58 79 80 81 82 83 84 85 86 87"/>
    <Unknown index="19" dependencies="30 34 36 37 43 44 50 51 58 79 80 81 82"/>
    <Unknown index="20" dependencies="30 34 36 37 43 45 50 51 58 79 80 81 82"/>
    <Unknown index="21" dependencies=""/>
    <Unknown index="22" dependencies=""/>
    <Unknown index="23" dependencies="30 34 35 36 37 48 49 58 87"/>
    <Unknown index="24" dependencies="30 34 36 37 50 51 55 58 79 80 81 82"/>
    <Unknown index="25" dependencies="30 34 35 36 37 58"/>
    <Unknown index="26" dependencies="30 34 35 36 37 58"/>
    <Unknown index="27" dependencies="30 34 35 36 37 58 87"/>
    <Unknown index="28" dependencies="30 34 36 37 58"/>
    <Unknown index="60" dependencies="30 34 35 36 37 48 49 50 51 55 58 79 80 81 82 87"/>
    <Unknown index="61" dependencies="30 34 35 36 37 48 49 58 87"/>
    <Unknown index="62" dependencies="30 34 36 37 50 51 55 58 79 80 81 82"/>
    <Unknown index="63" dependencies="79"/>
    <Unknown index="64" dependencies="80"/>
    <Unknown index="65" dependencies="81"/>
    <Unknown index="66" dependencies="82"/>
    <Unknown index="67" dependencies="83"/>
    <Unknown index="68" dependencies="84"/>
    <Unknown index="69" dependencies="85"/>
    <Unknown index="70" dependencies="86"/>
    <Unknown index="71" dependencies="30 34 35 36 37 58"/>
    <Unknown index="72" dependencies="30 34 35 36 37 58"/>
    <Unknown index="73" dependencies="30 34 35 36 37 58"/>
    <Unknown index="74" dependencies="30 34 35 36 37 58"/>
  </InitialUnknowns>
</ModelStructure>
</fmiModelDescription>
