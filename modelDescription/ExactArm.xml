<?xml version="1.0" encoding="UTF-8"?>
<!-- ExactArm.fmu: the arm with link 2 geometrically exact (an inextensible elastica of any
     deflection; docs/exact-model.md) behind the plant's interface. Generated from
     RigidFlexibleArm.xml by scripts/gen-exactarm-xml.py: do not edit by hand. -->
<fmiModelDescription fmiVersion="2.0" modelName="ExactArm" guid="{9d3c71a4-5b2e-4f08-a6d1-e07c2b8f4a15}"
  description="Planar two-link rigid-flexible manipulator with link 2 geometrically exact: an inextensible Euler-Bernoulli elastica of any deflection, its angle field a Ritz sum of the clamped-mass modes slopes. Default parameters: set A (De Luca and Siciliano 1991, link 1 rigid)."
  author="rigid-flexible arm co-simulation project" version="0.1.0" generationTool="scripts/gen-exactarm-xml.py, checked by fmi2-codegen" variableNamingConvention="flat" numberOfEventIndicators="0">
<ModelExchange modelIdentifier="ExactArm" needsExecutionTool="false" completedIntegratorStepNotNeeded="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
<CoSimulation modelIdentifier="ExactArm" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
  <ScalarVariable name="q1" valueReference="14" description="projection of the deflection on clamped-mass mode 1, weighted by the mass (int rho phi_1 y + m_tip phi_1(L2) y(L2) + J_tip phi_1'(L2) psi(L2), over m_1); the modal coordinate in the small-deflection limit (0 when n_modes &lt; 1)" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="q2" valueReference="15" description="projection of the deflection on clamped-mass mode 2, weighted by the mass (int rho phi_2 y + m_tip phi_2(L2) y(L2) + J_tip phi_2'(L2) psi(L2), over m_2); the modal coordinate in the small-deflection limit (0 when n_modes &lt; 2)" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="dq1" valueReference="16" description="rate of q1" causality="output" variability="continuous">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="dq2" valueReference="17" description="rate of q2" causality="output" variability="continuous">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="w_tip" valueReference="18" description="transverse deflection of the tip in the frame of the clamped tangent (exact: the tip's coordinate normal to that tangent)" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="x_tip" valueReference="19" description="tip position x, the bent link's axial shortening included" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="y_tip" valueReference="20" description="tip position y, the bent link's axial shortening included" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="y1" valueReference="21" description="redefined output y1 = theta1 (paper eq. 4)" causality="output" variability="continuous">
    <Real unit="rad"/>
  </ScalarVariable>
  <ScalarVariable name="y2" valueReference="22" description="redefined output y2 = theta2 + alpha/L2 * w(L2) (paper eqs. 4-6)" causality="output" variability="continuous">
    <Real unit="rad"/>
  </ScalarVariable>
  <ScalarVariable name="energy" valueReference="23" description="total mechanical energy H = T + 1/2 int EI psi'^2 ds" causality="output" variability="continuous">
    <Real unit="J"/>
  </ScalarVariable>
  <ScalarVariable name="strain1" valueReference="24" description="bending strain at gauge 1: (thickness/2) times the exact curvature dpsi/ds at arc length gauge1_x" causality="output" variability="continuous">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="strain2" valueReference="25" description="bending strain at gauge 2: (thickness/2) times the exact curvature dpsi/ds at arc length gauge2_x" causality="output" variability="continuous">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="work_input" valueReference="26" description="integral of dtheta^T (u + d) since initialisation" causality="output" variability="continuous">
    <Real unit="J"/>
  </ScalarVariable>
  <ScalarVariable name="energy_dissipated" valueReference="27" description="integral of joint and structural damping power since initialisation" causality="output" variability="continuous">
    <Real unit="J"/>
  </ScalarVariable>
  <ScalarVariable name="omega_ratio" valueReference="28" description="|dtheta1 + dtheta2| / omega_soft: always 0 (no softening limit)" causality="output" variability="continuous">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="deflection_ratio" valueReference="29" description="|w_tip| / (deflection_limit * L2): how far the run goes past the assumed-modes models' small-deflection bound (no limit of this plant)" causality="output" variability="continuous">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="f1" valueReference="50" description="natural frequency of clamped-mass mode 1: the clamped link's linearisation" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="Hz"/>
  </ScalarVariable>
  <ScalarVariable name="f2" valueReference="51" description="natural frequency of clamped-mass mode 2: the clamped link's linearisation" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="Hz"/>
  </ScalarVariable>
  <ScalarVariable name="omega_soft" valueReference="52" description="no centrifugal softening: the exact kinematics stiffen a spinning link; reads 1.7976931348623157e308, the largest finite double" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="rad/s"/>
  </ScalarVariable>
  <ScalarVariable name="alpha_star" valueReference="53" description="L2 / (phi(L2)^T Mqq^-1 v) of the linearisation: output redefinition with alpha below it keeps the small-deflection zero dynamics stable" causality="calculatedParameter" variability="fixed" initial="calculated">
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
  <ScalarVariable name="q1_0" valueReference="121" description="initial coefficient a_1 of shape function 1 (the slope of mode 1) in the angle field of link 2; q1 in the small-deflection limit (must be 0 when n_modes &lt; 1)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="q2_0" valueReference="122" description="initial coefficient a_2 of shape function 2 (the slope of mode 2) in the angle field of link 2; q2 in the small-deflection limit (must be 0 when n_modes &lt; 2)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dq1_0" valueReference="123" description="initial rate of a_1 (must be 0 when n_modes &lt; 1)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dq2_0" valueReference="124" description="initial rate of a_2 (must be 0 when n_modes &lt; 2)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="max_internal_step" valueReference="125" description="largest RK6 sub-step inside doStep (each communication step is split evenly)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="s" min="0.0000001" max="1.0" start="0.001"/>
  </ScalarVariable>
  <ScalarVariable name="deflection_limit" valueReference="126" description="the assumed-modes models' small-deflection bound as a fraction of L2, for deflection_ratio and deflection_exceeded" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.000001" max="10.0" start="0.1"/>
  </ScalarVariable>
  <ScalarVariable name="validity_hold_time" valueReference="127" description="a validity limit crossed again within this time of the last crossing belongs to the same episode (reported once)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="s" min="0.0" max="1000000.0" start="0.5"/>
  </ScalarVariable>
  <ScalarVariable name="min_internal_step" valueReference="128" description="smallest RK6 sub-step doStep accepts: a beam so stiff that the accuracy bound 0.2 / omega_max falls below it is an error, not an endless step" causality="parameter" variability="fixed" initial="exact">
    <Real unit="s" min="0.000000000001" max="1.0" start="0.0000001"/>
  </ScalarVariable>
  <ScalarVariable name="n_modes" valueReference="0" description="shape functions of link 2's angle field (1 to 6): the resolution; 3 is within 0.01 % of peak w_tip of a converged solution on the paper's runs (docs/exact-model.md)" causality="parameter" variability="fixed" initial="exact">
    <Integer min="1" max="6" start="3"/>
  </ScalarVariable>
  <ScalarVariable name="max_substeps" valueReference="1" description="most RK6 sub-steps one doStep may take (a longer communication step is an error naming the count it would need)" causality="parameter" variability="fixed" initial="exact">
    <Integer min="1" max="10000000" start="100000"/>
  </ScalarVariable>
  <ScalarVariable name="validity_warning" valueReference="0" description="latched: the run has left this plant's validity domain; never: the elastica holds at any deflection up to the half turn past which a step fails" causality="output" variability="discrete">
    <Boolean/>
  </ScalarVariable>
  <ScalarVariable name="softening_exceeded" valueReference="1" description="always false: no softening limit" causality="output" variability="discrete">
    <Boolean/>
  </ScalarVariable>
  <ScalarVariable name="deflection_exceeded" valueReference="2" description="latched: |w_tip| reached deflection_limit * L2, the assumed-modes models' small-deflection bound (information: no limit of this plant)" causality="output" variability="discrete">
    <Boolean/>
  </ScalarVariable>
  <ScalarVariable name="q3" valueReference="30" description="projection of the deflection on clamped-mass mode 3, weighted by the mass (int rho phi_3 y + m_tip phi_3(L2) y(L2) + J_tip phi_3'(L2) psi(L2), over m_3); the modal coordinate in the small-deflection limit (0 when n_modes &lt; 3)" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="q4" valueReference="31" description="projection of the deflection on clamped-mass mode 4, weighted by the mass (int rho phi_4 y + m_tip phi_4(L2) y(L2) + J_tip phi_4'(L2) psi(L2), over m_4); the modal coordinate in the small-deflection limit (0 when n_modes &lt; 4)" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="q5" valueReference="32" description="projection of the deflection on clamped-mass mode 5, weighted by the mass (int rho phi_5 y + m_tip phi_5(L2) y(L2) + J_tip phi_5'(L2) psi(L2), over m_5); the modal coordinate in the small-deflection limit (0 when n_modes &lt; 5)" causality="output" variability="continuous">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="q6" valueReference="33" description="projection of the deflection on clamped-mass mode 6, weighted by the mass (int rho phi_6 y + m_tip phi_6(L2) y(L2) + J_tip phi_6'(L2) psi(L2), over m_6); the modal coordinate in the small-deflection limit (0 when n_modes &lt; 6)" causality="output" variability="continuous">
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
  <ScalarVariable name="f3" valueReference="54" description="natural frequency of clamped-mass mode 3: the clamped link's linearisation" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="Hz"/>
  </ScalarVariable>
  <ScalarVariable name="f4" valueReference="55" description="natural frequency of clamped-mass mode 4: the clamped link's linearisation" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="Hz"/>
  </ScalarVariable>
  <ScalarVariable name="f5" valueReference="56" description="natural frequency of clamped-mass mode 5: the clamped link's linearisation" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="Hz"/>
  </ScalarVariable>
  <ScalarVariable name="f6" valueReference="57" description="natural frequency of clamped-mass mode 6: the clamped link's linearisation" causality="calculatedParameter" variability="fixed" initial="calculated">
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
  <ScalarVariable name="q3_0" valueReference="133" description="initial coefficient a_3 of shape function 3 (the slope of mode 3) in the angle field of link 2; q3 in the small-deflection limit (must be 0 when n_modes &lt; 3)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="q4_0" valueReference="134" description="initial coefficient a_4 of shape function 4 (the slope of mode 4) in the angle field of link 2; q4 in the small-deflection limit (must be 0 when n_modes &lt; 4)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="q5_0" valueReference="135" description="initial coefficient a_5 of shape function 5 (the slope of mode 5) in the angle field of link 2; q5 in the small-deflection limit (must be 0 when n_modes &lt; 5)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="q6_0" valueReference="136" description="initial coefficient a_6 of shape function 6 (the slope of mode 6) in the angle field of link 2; q6 in the small-deflection limit (must be 0 when n_modes &lt; 6)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dq3_0" valueReference="137" description="initial rate of a_3 (must be 0 when n_modes &lt; 3)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dq4_0" valueReference="138" description="initial rate of a_4 (must be 0 when n_modes &lt; 4)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dq5_0" valueReference="139" description="initial rate of a_5 (must be 0 when n_modes &lt; 5)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dq6_0" valueReference="140" description="initial rate of a_6 (must be 0 when n_modes &lt; 6)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="geometric_stiffening" valueReference="3" description="always true: the exact kinematics include every geometric effect; false is refused (the paper's model is RigidFlexibleArm.fmu)" causality="parameter" variability="fixed" initial="exact">
    <Boolean start="true"/>
  </ScalarVariable>
  <ScalarVariable name="validity_returns_warning" valueReference="4" description="kept for the plant's interface: this plant has no validity limit, so no step returns fmi2Warning whatever its value" causality="parameter" variability="fixed" initial="exact">
    <Boolean start="true"/>
  </ScalarVariable>
  <ScalarVariable name="der(theta1)" valueReference="300" description="time derivative of theta1 (a Model Exchange state derivative; equals dtheta1)" causality="local" variability="continuous" initial="calculated">
    <Real unit="rad/s" derivative="5"/>
  </ScalarVariable>
  <ScalarVariable name="der(theta2)" valueReference="301" description="time derivative of theta2 (a Model Exchange state derivative; equals dtheta2)" causality="local" variability="continuous" initial="calculated">
    <Real unit="rad/s" derivative="6"/>
  </ScalarVariable>
  <ScalarVariable name="der(a1)" valueReference="302" description="time derivative of a1 (a Model Exchange state derivative; equals da1)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s" derivative="107"/>
  </ScalarVariable>
  <ScalarVariable name="der(a2)" valueReference="303" description="time derivative of a2 (a Model Exchange state derivative; equals da2)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s" derivative="108"/>
  </ScalarVariable>
  <ScalarVariable name="der(a3)" valueReference="304" description="time derivative of a3 (a Model Exchange state derivative; equals da3)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s" derivative="109"/>
  </ScalarVariable>
  <ScalarVariable name="der(a4)" valueReference="305" description="time derivative of a4 (a Model Exchange state derivative; equals da4)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s" derivative="110"/>
  </ScalarVariable>
  <ScalarVariable name="der(a5)" valueReference="306" description="time derivative of a5 (a Model Exchange state derivative; equals da5)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s" derivative="111"/>
  </ScalarVariable>
  <ScalarVariable name="der(a6)" valueReference="307" description="time derivative of a6 (a Model Exchange state derivative; equals da6)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s" derivative="112"/>
  </ScalarVariable>
  <ScalarVariable name="der(dtheta1)" valueReference="308" description="time derivative of dtheta1: the acceleration the equations of motion give (a Model Exchange state derivative)" causality="local" variability="continuous" initial="calculated">
    <Real unit="rad/s2" derivative="7"/>
  </ScalarVariable>
  <ScalarVariable name="der(dtheta2)" valueReference="309" description="time derivative of dtheta2: the acceleration the equations of motion give (a Model Exchange state derivative)" causality="local" variability="continuous" initial="calculated">
    <Real unit="rad/s2" derivative="8"/>
  </ScalarVariable>
  <ScalarVariable name="der(da1)" valueReference="310" description="time derivative of da1: the acceleration of shape function 1 the equations of motion give (a Model Exchange state derivative)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s2" derivative="113"/>
  </ScalarVariable>
  <ScalarVariable name="der(da2)" valueReference="311" description="time derivative of da2: the acceleration of shape function 2 the equations of motion give (a Model Exchange state derivative)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s2" derivative="114"/>
  </ScalarVariable>
  <ScalarVariable name="der(da3)" valueReference="312" description="time derivative of da3: the acceleration of shape function 3 the equations of motion give (a Model Exchange state derivative)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s2" derivative="115"/>
  </ScalarVariable>
  <ScalarVariable name="der(da4)" valueReference="313" description="time derivative of da4: the acceleration of shape function 4 the equations of motion give (a Model Exchange state derivative)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s2" derivative="116"/>
  </ScalarVariable>
  <ScalarVariable name="der(da5)" valueReference="314" description="time derivative of da5: the acceleration of shape function 5 the equations of motion give (a Model Exchange state derivative)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s2" derivative="117"/>
  </ScalarVariable>
  <ScalarVariable name="der(da6)" valueReference="315" description="time derivative of da6: the acceleration of shape function 6 the equations of motion give (a Model Exchange state derivative)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s2" derivative="118"/>
  </ScalarVariable>
  <ScalarVariable name="der(work_input)" valueReference="316" description="power of the joint torques, dtheta^T (u + d) (a Model Exchange state derivative)" causality="local" variability="continuous" initial="calculated">
    <Real unit="W" derivative="21"/>
  </ScalarVariable>
  <ScalarVariable name="der(energy_dissipated)" valueReference="317" description="joint and structural damping power (a Model Exchange state derivative)" causality="local" variability="continuous" initial="calculated">
    <Real unit="W" derivative="22"/>
  </ScalarVariable>
  <ScalarVariable name="a1" valueReference="400" description="coefficient of shape function 1 (the slope of clamped-mass mode 1) in the angle field of link 2: a Model Exchange state (0 when n_modes &lt; 1)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="a2" valueReference="401" description="coefficient of shape function 2 (the slope of clamped-mass mode 2) in the angle field of link 2: a Model Exchange state (0 when n_modes &lt; 2)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="a3" valueReference="402" description="coefficient of shape function 3 (the slope of clamped-mass mode 3) in the angle field of link 2: a Model Exchange state (0 when n_modes &lt; 3)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="a4" valueReference="403" description="coefficient of shape function 4 (the slope of clamped-mass mode 4) in the angle field of link 2: a Model Exchange state (0 when n_modes &lt; 4)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="a5" valueReference="404" description="coefficient of shape function 5 (the slope of clamped-mass mode 5) in the angle field of link 2: a Model Exchange state (0 when n_modes &lt; 5)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="a6" valueReference="405" description="coefficient of shape function 6 (the slope of clamped-mass mode 6) in the angle field of link 2: a Model Exchange state (0 when n_modes &lt; 6)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m"/>
  </ScalarVariable>
  <ScalarVariable name="da1" valueReference="406" description="rate of a1: a Model Exchange state (0 when n_modes &lt; 1)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="da2" valueReference="407" description="rate of a2: a Model Exchange state (0 when n_modes &lt; 2)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="da3" valueReference="408" description="rate of a3: a Model Exchange state (0 when n_modes &lt; 3)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="da4" valueReference="409" description="rate of a4: a Model Exchange state (0 when n_modes &lt; 4)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="da5" valueReference="410" description="rate of a5: a Model Exchange state (0 when n_modes &lt; 5)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="da6" valueReference="411" description="rate of a6: a Model Exchange state (0 when n_modes &lt; 6)" causality="local" variability="continuous" initial="calculated">
    <Real unit="m/s"/>
  </ScalarVariable>
  <ScalarVariable name="n_nodes" valueReference="2" description="Gauss-Legendre nodes over link 2 for the centreline integrals (4 to 24); 8 integrates 3 shape functions to 1e-7 of peak w_tip" causality="parameter" variability="fixed" initial="exact">
    <Integer min="4" max="24" start="8"/>
  </ScalarVariable>
  <ScalarVariable name="damping_law" valueReference="3" description="structural damping of link 2: 0 modal (2 zeta_i omega_i m_i on the curvature field's modal components, as the assumed-modes plant), 1 Kelvin-Voigt on the curvature rate (eta = 2 zeta1 / omega_1; mode i then has zeta1 omega_i / omega_1)" causality="parameter" variability="fixed" initial="exact">
    <Integer min="0" max="1" start="0"/>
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
  <Derivatives>
    <Unknown index="89" dependencies="7"/>
    <Unknown index="90" dependencies="8"/>
    <Unknown index="91" dependencies="113"/>
    <Unknown index="92" dependencies="114"/>
    <Unknown index="93" dependencies="115"/>
    <Unknown index="94" dependencies="116"/>
    <Unknown index="95" dependencies="117"/>
    <Unknown index="96" dependencies="118"/>
    <Unknown index="97" dependencies="1 2 3 4 5 6 7 8 107 108 109 110 111 112 113 114 115 116 117 118"/>
    <Unknown index="98" dependencies="1 2 3 4 5 6 7 8 107 108 109 110 111 112 113 114 115 116 117 118"/>
    <Unknown index="99" dependencies="1 2 3 4 5 6 7 8 107 108 109 110 111 112 113 114 115 116 117 118"/>
    <Unknown index="100" dependencies="1 2 3 4 5 6 7 8 107 108 109 110 111 112 113 114 115 116 117 118"/>
    <Unknown index="101" dependencies="1 2 3 4 5 6 7 8 107 108 109 110 111 112 113 114 115 116 117 118"/>
    <Unknown index="102" dependencies="1 2 3 4 5 6 7 8 107 108 109 110 111 112 113 114 115 116 117 118"/>
    <Unknown index="103" dependencies="1 2 3 4 5 6 7 8 107 108 109 110 111 112 113 114 115 116 117 118"/>
    <Unknown index="104" dependencies="1 2 3 4 5 6 7 8 107 108 109 110 111 112 113 114 115 116 117 118"/>
    <Unknown index="105" dependencies="1 2 3 4 7 8"/>
    <Unknown index="106" dependencies="7 8 113 114 115 116 117 118"/>
  </Derivatives>
  <InitialUnknowns>
    <Unknown index="5" dependencies="46"/>
    <Unknown index="6" dependencies="47"/>
    <Unknown index="7" dependencies="48"/>
    <Unknown index="8" dependencies="49"/>
    <Unknown index="9" dependencies="50 51 79 80 81 82"/>
    <Unknown index="10" dependencies="50 51 79 80 81 82"/>
    <Unknown index="11" dependencies="50 51 52 53 79 80 81 82 83 84 85 86"/>
    <Unknown index="12" dependencies="50 51 52 53 79 80 81 82 83 84 85 86"/>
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
    <Unknown index="63" dependencies="50 51 79 80 81 82"/>
    <Unknown index="64" dependencies="50 51 79 80 81 82"/>
    <Unknown index="65" dependencies="50 51 79 80 81 82"/>
    <Unknown index="66" dependencies="50 51 79 80 81 82"/>
    <Unknown index="67" dependencies="50 51 52 53 79 80 81 82 83 84 85 86"/>
    <Unknown index="68" dependencies="50 51 52 53 79 80 81 82 83 84 85 86"/>
    <Unknown index="69" dependencies="50 51 52 53 79 80 81 82 83 84 85 86"/>
    <Unknown index="70" dependencies="50 51 52 53 79 80 81 82 83 84 85 86"/>
    <Unknown index="71" dependencies="30 34 35 36 37 58"/>
    <Unknown index="72" dependencies="30 34 35 36 37 58"/>
    <Unknown index="73" dependencies="30 34 35 36 37 58"/>
    <Unknown index="74" dependencies="30 34 35 36 37 58"/>
    <Unknown index="89"/>
    <Unknown index="90"/>
    <Unknown index="91"/>
    <Unknown index="92"/>
    <Unknown index="93"/>
    <Unknown index="94"/>
    <Unknown index="95"/>
    <Unknown index="96"/>
    <Unknown index="97"/>
    <Unknown index="98"/>
    <Unknown index="99"/>
    <Unknown index="100"/>
    <Unknown index="101"/>
    <Unknown index="102"/>
    <Unknown index="103"/>
    <Unknown index="104"/>
    <Unknown index="105"/>
    <Unknown index="106"/>
    <Unknown index="107" dependencies="50"/>
    <Unknown index="108" dependencies="51"/>
    <Unknown index="109" dependencies="79"/>
    <Unknown index="110" dependencies="80"/>
    <Unknown index="111" dependencies="81"/>
    <Unknown index="112" dependencies="82"/>
    <Unknown index="113" dependencies="52"/>
    <Unknown index="114" dependencies="53"/>
    <Unknown index="115" dependencies="83"/>
    <Unknown index="116" dependencies="84"/>
    <Unknown index="117" dependencies="85"/>
    <Unknown index="118" dependencies="86"/>
  </InitialUnknowns>
</ModelStructure>
</fmiModelDescription>
