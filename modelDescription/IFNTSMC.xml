<?xml version="1.0" encoding="UTF-8"?>
<!-- Single source of truth for the variables of IFNTSMC.fmu (fmi2-codegen -> fmus/ifntsmc/src/adapter.rs).
     Law: docs/controller.md; defaults: the paper's 2-mode set (section 6) and, for the
     gains the paper leaves open, the output of `flexarm-cosim tune` (README "Tuning").
     Sampling: u depends directly on the inputs (evaluated at fmi2GetReal from the inputs set);
     fmi2DoStep stores s and the step length for the next backward-difference sdot. -->
<fmiModelDescription fmiVersion="2.0" modelName="IFNTSMC" guid="{3e7d2c91-6a4b-4f08-b1d5-9c2e8f4a7b63}"
  description="Improved fuzzy non-singular terminal sliding mode controller (Xu et al. 2022) with output redefinition and PD stabilisation of the flexible dynamics; baselines SMC, NTSMC, FNTSMC selectable by the method parameter."
  author="rigid-flexible arm co-simulation project" version="0.1.0" generationTool="hand-written, checked by fmi2-codegen" variableNamingConvention="flat" numberOfEventIndicators="0">
<CoSimulation modelIdentifier="IFNTSMC" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
<UnitDefinitions>
  <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
  <Unit name="rad"><BaseUnit rad="1"/></Unit>
  <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
  <Unit name="rad/s2"><BaseUnit rad="1" s="-2"/></Unit>
  <Unit name="m"><BaseUnit m="1"/></Unit>
  <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
  <Unit name="1/s"><BaseUnit s="-1"/></Unit>
  <Unit name="Hz"><BaseUnit s="-1"/></Unit>
  <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
  <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
  <Unit name="kg"><BaseUnit kg="1"/></Unit>
  <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
  <Unit name="kg/m"><BaseUnit kg="1" m="-1"/></Unit>
  <Unit name="N.m2"><BaseUnit kg="1" m="3" s="-2"/></Unit>
  <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
  <Unit name="s"><BaseUnit s="1"/></Unit>
</UnitDefinitions>
<LogCategories>
  <Category name="logStatusError" description="errors: always reported"/>
  <Category name="logStatusWarning" description="warnings"/>
  <Category name="logCalls" description="every FMI call (debug)"/>
</LogCategories>
<DefaultExperiment startTime="0.0" stopTime="5.0" stepSize="0.002"/>
<ModelVariables>
  <ScalarVariable name="theta1" valueReference="0" description="measured theta1" causality="input" variability="continuous">
    <Real unit="rad" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="theta2" valueReference="1" description="measured theta2" causality="input" variability="continuous">
    <Real unit="rad" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dtheta1" valueReference="2" description="measured dtheta1" causality="input" variability="continuous">
    <Real unit="rad/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dtheta2" valueReference="3" description="measured dtheta2" causality="input" variability="continuous">
    <Real unit="rad/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="q1" valueReference="4" description="modal coordinate 1 (from the plant or an estimator)" causality="input" variability="continuous">
    <Real unit="m" min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="q2" valueReference="5" description="modal coordinate 2" causality="input" variability="continuous">
    <Real unit="m" min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dq1" valueReference="6" description="rate of q1" causality="input" variability="continuous">
    <Real unit="m/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dq2" valueReference="7" description="rate of q2" causality="input" variability="continuous">
    <Real unit="m/s" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="yd1" valueReference="8" description="reference of y1" causality="input" variability="continuous">
    <Real unit="rad" min="-1000000.0" max="1000000.0" start="0.5"/>
  </ScalarVariable>
  <ScalarVariable name="yd2" valueReference="9" description="reference of y2" causality="input" variability="continuous">
    <Real unit="rad" min="-1000000.0" max="1000000.0" start="0.5"/>
  </ScalarVariable>
  <ScalarVariable name="dyd1" valueReference="10" description="first derivative of yd1" causality="input" variability="continuous">
    <Real unit="rad/s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="dyd2" valueReference="11" description="first derivative of yd2" causality="input" variability="continuous">
    <Real unit="rad/s" min="-1000000000.0" max="1000000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="ddyd1" valueReference="12" description="second derivative of yd1" causality="input" variability="continuous">
    <Real unit="rad/s2" min="-1000000000.0" max="1000000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="ddyd2" valueReference="13" description="second derivative of yd2" causality="input" variability="continuous">
    <Real unit="rad/s2" min="-1000000000.0" max="1000000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="u1" valueReference="20" description="joint 1 torque command u_ex + u_in + u_m, limited" causality="output" variability="continuous">
    <Real unit="N.m"/>
  </ScalarVariable>
  <ScalarVariable name="u2" valueReference="21" description="joint 2 torque command" causality="output" variability="continuous">
    <Real unit="N.m"/>
  </ScalarVariable>
  <ScalarVariable name="s1" valueReference="22" description="sliding variable of joint 1" causality="output" variability="continuous">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="s2" valueReference="23" description="sliding variable of joint 2" causality="output" variability="continuous">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="um1" valueReference="24" description="fuzzy compensation of joint 1 (0 for SMC, NTSMC)" causality="output" variability="continuous">
    <Real unit="N.m"/>
  </ScalarVariable>
  <ScalarVariable name="um2" valueReference="25" description="fuzzy compensation of joint 2" causality="output" variability="continuous">
    <Real unit="N.m"/>
  </ScalarVariable>
  <ScalarVariable name="y1" valueReference="26" description="redefined output y1 from the inputs" causality="output" variability="continuous">
    <Real unit="rad"/>
  </ScalarVariable>
  <ScalarVariable name="y2" valueReference="27" description="redefined output y2 = theta2 + alpha/L2 w(L2), nominal mode shapes" causality="output" variability="continuous">
    <Real unit="rad"/>
  </ScalarVariable>
  <ScalarVariable name="sdot1" valueReference="28" description="backward difference of s1 over the last step (0 at the first sample)" causality="output" variability="continuous">
    <Real unit="1/s"/>
  </ScalarVariable>
  <ScalarVariable name="sdot2" valueReference="29" description="backward difference of s2" causality="output" variability="continuous">
    <Real unit="1/s"/>
  </ScalarVariable>
  <ScalarVariable name="uex1" valueReference="30" description="output-tracking part u_ex of joint 1" causality="output" variability="continuous">
    <Real unit="N.m"/>
  </ScalarVariable>
  <ScalarVariable name="uex2" valueReference="31" description="output-tracking part u_ex of joint 2" causality="output" variability="continuous">
    <Real unit="N.m"/>
  </ScalarVariable>
  <ScalarVariable name="uin1" valueReference="32" description="PD part u_in = Kq q + Kqd dq of joint 1" causality="output" variability="continuous">
    <Real unit="N.m"/>
  </ScalarVariable>
  <ScalarVariable name="uin2" valueReference="33" description="PD part of joint 2" causality="output" variability="continuous">
    <Real unit="N.m"/>
  </ScalarVariable>
  <ScalarVariable name="alpha_star" valueReference="40" description="stability bound of alpha for the nominal model" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="pib_max_real" valueReference="41" description="largest real part of the eigenvalues of Pi_B (paper eq. 17, corrected) at the target" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="1/s"/>
  </ScalarVariable>
  <ScalarVariable name="cl_spectral_radius" valueReference="42" description="spectral radius of the linearised sampled closed loop at the target (stable below 1), by central secants of amplitude lin_amplitude: for the NTSM methods it depends on that amplitude (docs/controller.md)" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="cl_slowest_rate" valueReference="43" description="continuous-time equivalent of its slowest mode, max Re(ln lambda)/check_step, at the secant amplitude lin_amplitude (NTSM methods: amplitude-dependent, docs/controller.md)" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real unit="1/s"/>
  </ScalarVariable>
  <ScalarVariable name="fuzzy_slope_gain" valueReference="44" description="2 max over theta2 of ||Z||_inf times max |du_m/ds_dot|: the gain of the one-sample loop through the fuzzy compensator per unit ds/de_dot; times the largest ds/de_dot of a run it bounds that loop's gain (the tuning makes it 0.5 along the step; below 1: no period-2 cycle)" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="alpha" valueReference="100" description="output-redefinition parameter (paper: 0.65 for 2 modes, 0.7 for 1 mode)" causality="parameter" variability="fixed" initial="exact">
    <Real min="-1.0" max="1.0" start="0.65"/>
  </ScalarVariable>
  <ScalarVariable name="beta1" valueReference="101" description="NTSM surface coefficient of joint 1" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.000000001" max="1000000.0" start="0.9"/>
  </ScalarVariable>
  <ScalarVariable name="beta2" valueReference="102" description="NTSM surface coefficient of joint 2" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.000000001" max="1000000.0" start="0.9"/>
  </ScalarVariable>
  <ScalarVariable name="ks1" valueReference="103" description="reaching-law gain Ks of joint 1" causality="parameter" variability="fixed" initial="exact">
    <Real unit="1/s" min="0.0" max="1000000.0" start="80.0"/>
  </ScalarVariable>
  <ScalarVariable name="ks2" valueReference="104" description="reaching-law gain Ks of joint 2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="1/s" min="0.0" max="1000000.0" start="80.0"/>
  </ScalarVariable>
  <ScalarVariable name="eps" valueReference="105" description="switching gain eps of the reaching law" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.0" max="1000000.0" start="0.01"/>
  </ScalarVariable>
  <ScalarVariable name="c1" valueReference="106" description="SMC slope of joint 1 (tuned)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="1/s" min="0.0" max="1000000.0" start="2.0"/>
  </ScalarVariable>
  <ScalarVariable name="c2" valueReference="107" description="SMC slope of joint 2 (tuned)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="1/s" min="0.0" max="1000000.0" start="2.0"/>
  </ScalarVariable>
  <ScalarVariable name="kq11" valueReference="108" description="Kq entry joint 1, mode 1" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N/m" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="kq12" valueReference="109" description="Kq entry joint 1, mode 2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N/m" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="kq21" valueReference="110" description="Kq entry joint 2, mode 1 (tuned)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N/m" min="-1000000.0" max="1000000.0" start="320.0"/>
  </ScalarVariable>
  <ScalarVariable name="kq22" valueReference="111" description="Kq entry joint 2, mode 2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N/m" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="kqd11" valueReference="112" description="Kqd entry joint 1, mode 1" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N.s/m" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="kqd12" valueReference="113" description="Kqd entry joint 1, mode 2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N.s/m" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="kqd21" valueReference="114" description="Kqd entry joint 2, mode 1 (tuned)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N.s/m" min="-1000000.0" max="1000000.0" start="4.0"/>
  </ScalarVariable>
  <ScalarVariable name="kqd22" valueReference="115" description="Kqd entry joint 2, mode 2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N.s/m" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="fz_Ds" valueReference="116" description="initial fuzzy input universe half-width D for s (tuned)" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.000000000001" max="1000000.0" start="0.5"/>
  </ScalarVariable>
  <ScalarVariable name="fz_Dsd" valueReference="117" description="initial fuzzy input universe half-width D for sdot (loop-gain bound)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="1/s" min="0.000000000001" max="1000000.0" start="424.64607414840134"/>
  </ScalarVariable>
  <ScalarVariable name="fz_Y" valueReference="118" description="initial fuzzy output universe half-width Y (tuned)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N.m" min="0.000000000001" max="1000000.0" start="3.0"/>
  </ScalarVariable>
  <ScalarVariable name="vu_tau" valueReference="119" description="variable-universe exponent tau, 0 &lt; tau &lt; 1 (tuned)" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.0" max="1.0" start="0.9"/>
  </ScalarVariable>
  <ScalarVariable name="vu_xi" valueReference="120" description="variable-universe floor xi &gt; 0 (tuned)" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.0" max="10.0" start="3.2"/>
  </ScalarVariable>
  <ScalarVariable name="phi" valueReference="121" description="boundary-layer half-width of sat(s/phi) when switching = boundaryLayer" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.000000000001" max="1000000.0" start="0.05"/>
  </ScalarVariable>
  <ScalarVariable name="torque_limit1" valueReference="122" description="|u1| limit" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N.m" min="0.0" max="1000000.0" start="100.0"/>
  </ScalarVariable>
  <ScalarVariable name="torque_limit2" valueReference="123" description="|u2| limit" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N.m" min="0.0" max="1000000.0" start="100.0"/>
  </ScalarVariable>
  <ScalarVariable name="lin_amplitude" valueReference="124" description="secant amplitude of the closed-loop linearisation check" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.000000000001" max="1.0" start="0.0001"/>
  </ScalarVariable>
  <ScalarVariable name="check_step" valueReference="125" description="sample period of the closed-loop linearisation check" causality="parameter" variability="fixed" initial="exact">
    <Real unit="s" min="0.000001" max="1.0" start="0.002"/>
  </ScalarVariable>
  <ScalarVariable name="L1" valueReference="126" description="nominal model: length of link 1" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="0.001" max="100.0" start="0.5"/>
  </ScalarVariable>
  <ScalarVariable name="L2" valueReference="127" description="nominal model: length of link 2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="0.001" max="100.0" start="0.5"/>
  </ScalarVariable>
  <ScalarVariable name="J1" valueReference="128" description="nominal model: hub 1 plus link 1 inertia" causality="parameter" variability="fixed" initial="exact">
    <Real unit="kg.m2" min="0.0" max="1000000.0" start="0.10833333333333334"/>
  </ScalarVariable>
  <ScalarVariable name="m_hub" valueReference="129" description="nominal model: hub mass" causality="parameter" variability="fixed" initial="exact">
    <Real unit="kg" min="0.0" max="1000000.0" start="1.0"/>
  </ScalarVariable>
  <ScalarVariable name="J_hub" valueReference="130" description="nominal model: hub inertia" causality="parameter" variability="fixed" initial="exact">
    <Real unit="kg.m2" min="0.0" max="1000000.0" start="0.1"/>
  </ScalarVariable>
  <ScalarVariable name="rho" valueReference="131" description="nominal model: linear density of link 2" causality="parameter" variability="fixed" initial="exact">
    <Real unit="kg/m" min="0.000001" max="1000000.0" start="0.2"/>
  </ScalarVariable>
  <ScalarVariable name="EI" valueReference="132" description="nominal model: bending stiffness" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N.m2" min="0.000001" max="1000000000.0" start="1.0"/>
  </ScalarVariable>
  <ScalarVariable name="m_tip" valueReference="133" description="nominal model: tip mass" causality="parameter" variability="fixed" initial="exact">
    <Real unit="kg" min="0.0" max="1000000.0" start="0.1"/>
  </ScalarVariable>
  <ScalarVariable name="J_tip" valueReference="134" description="nominal model: tip inertia" causality="parameter" variability="fixed" initial="exact">
    <Real unit="kg.m2" min="0.0" max="1000000.0" start="0.0005"/>
  </ScalarVariable>
  <ScalarVariable name="zeta1" valueReference="135" description="nominal model: damping ratio of mode 1" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.0" max="10.0" start="0.02"/>
  </ScalarVariable>
  <ScalarVariable name="zeta2" valueReference="136" description="nominal model: damping ratio of mode 2" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.0" max="10.0" start="0.02"/>
  </ScalarVariable>
  <ScalarVariable name="mu1" valueReference="137" description="nominal model: joint 1 damping" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N.m.s/rad" min="0.0" max="1000000.0" start="0.01"/>
  </ScalarVariable>
  <ScalarVariable name="mu2" valueReference="138" description="nominal model: joint 2 damping" causality="parameter" variability="fixed" initial="exact">
    <Real unit="N.m.s/rad" min="0.0" max="1000000.0" start="0.01"/>
  </ScalarVariable>
  <ScalarVariable name="max_internal_step" valueReference="139" description="RK6 sub-step of the nominal model in the linearisation check" causality="parameter" variability="fixed" initial="exact">
    <Real unit="s" min="0.0000001" max="1.0" start="0.001"/>
  </ScalarVariable>
  <ScalarVariable name="n_modes" valueReference="0" description="modes of the nominal model (1 or 2)" causality="parameter" variability="fixed" initial="exact">
    <Integer min="1" max="2" start="2"/>
  </ScalarVariable>
  <ScalarVariable name="p1" valueReference="1" description="NTSM exponent numerator p of joint 1 (odd)" causality="parameter" variability="fixed" initial="exact">
    <Integer min="1" max="99" start="9"/>
  </ScalarVariable>
  <ScalarVariable name="p2" valueReference="2" description="p of joint 2" causality="parameter" variability="fixed" initial="exact">
    <Integer min="1" max="99" start="9"/>
  </ScalarVariable>
  <ScalarVariable name="v1" valueReference="3" description="NTSM exponent denominator v of joint 1 (odd, 1 &lt; p/v &lt; 2)" causality="parameter" variability="fixed" initial="exact">
    <Integer min="1" max="99" start="7"/>
  </ScalarVariable>
  <ScalarVariable name="v2" valueReference="4" description="v of joint 2" causality="parameter" variability="fixed" initial="exact">
    <Integer min="1" max="99" start="7"/>
  </ScalarVariable>
  <ScalarVariable name="method" valueReference="5" description="control law: 1 SMC (linear surface, exponential reaching law), 2 NTSMC (non-singular terminal sliding mode), 3 FNTSMC (NTSMC + fuzzy compensator, fixed universes), 4 IFNTSMC (NTSMC + fuzzy compensator, variable universes). An Integer, not an Enumeration, so that importers without Enumeration support (libcosim) can set it" causality="parameter" variability="fixed" initial="exact">
    <Integer min="1" max="4" start="4"/>
  </ScalarVariable>
  <ScalarVariable name="switching" valueReference="6" description="switching function of the reaching law: 1 sgn(s), 2 boundary layer sat(s/phi) (an Integer for the same reason as method)" causality="parameter" variability="fixed" initial="exact">
    <Integer min="1" max="2" start="1"/>
  </ScalarVariable>
  <ScalarVariable name="law_invalid" valueReference="0" description="the unsaturated torque was not finite at this sample (set to 0)" causality="output" variability="discrete">
    <Boolean/>
  </ScalarVariable>
  <ScalarVariable name="strain1" valueReference="140" description="measured bending strain at gauge 1 (used when state_source = 1)" causality="input" variability="continuous">
    <Real min="-1.0" max="1.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="strain2" valueReference="141" description="measured bending strain at gauge 2 (used when state_source = 1)" causality="input" variability="continuous">
    <Real min="-1.0" max="1.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="state_source" valueReference="7" description="where the state comes from: 0 the state inputs (theta, dtheta, q, dq), 1 the sensors: theta1, theta2 and strain1, strain2 through the state estimator (q by least squares on the nominal mode shapes' curvature at the gauges, rates by a filtered differentiator; the other state inputs are ignored)" causality="parameter" variability="fixed" initial="exact">
    <Integer min="0" max="1" start="0"/>
  </ScalarVariable>
  <ScalarVariable name="thickness" valueReference="142" description="thickness of link 2: strain = thickness / 2 * curvature (the estimator's gauges)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="0.000001" max="1.0" start="0.0015"/>
  </ScalarVariable>
  <ScalarVariable name="gauge1_x" valueReference="143" description="position of strain gauge 1 along link 2 (the estimator's)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="0.0" max="100.0" start="0.02"/>
  </ScalarVariable>
  <ScalarVariable name="gauge2_x" valueReference="144" description="position of strain gauge 2 along link 2 (the estimator's)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="m" min="0.0" max="100.0" start="0.25"/>
  </ScalarVariable>
  <ScalarVariable name="cutoff_hz" valueReference="145" description="cut-off of the estimator's differentiator low-pass (keep it below half the sampling rate)" causality="parameter" variability="fixed" initial="exact">
    <Real unit="Hz" min="0.01" max="100000.0" start="50.0"/>
  </ScalarVariable>
</ModelVariables>
<ModelStructure>
  <Outputs>
    <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
    <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
    <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
    <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
    <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
    <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
    <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
    <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
    <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
    <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
    <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
    <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
    <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
    <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
    <Unknown index="81" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 82 83"/>
  </Outputs>
  <InitialUnknowns>
    <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 60 61 62 63 64 65 66 67 68 69 70 71 72 74 75 76 77 78 79 80 82 83 84 85 86 87 88"/>
    <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 60 61 62 63 64 65 66 67 68 69 70 71 72 74 75 76 77 78 79 80 82 83 84 85 86 87 88"/>
    <Unknown index="17" dependencies="1 3 9 11 35 40 75 77 79 82 83 84 85 86 87 88"/>
    <Unknown index="18" dependencies="2 4 5 6 7 8 10 12 34 36 41 61 65 67 68 74 76 78 79 82 83 84 85 86 87 88"/>
    <Unknown index="19" dependencies="1 3 9 11 35 40 50 51 52 53 54 75 77 79 82 83 84 85 86 87 88"/>
    <Unknown index="20" dependencies="2 4 5 6 7 8 10 12 34 36 41 50 51 52 53 54 61 65 67 68 74 76 78 79 82 83 84 85 86 87 88"/>
    <Unknown index="21" dependencies="1 82 83 84 85 86 87 88"/>
    <Unknown index="22" dependencies="2 5 6 34 61 65 67 68 74 82 83 84 85 86 87 88"/>
    <Unknown index="23" dependencies=""/>
    <Unknown index="24" dependencies=""/>
    <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 60 61 62 63 64 65 66 67 68 69 70 71 72 74 75 76 77 78 79 80 82 83 84 85 86 87 88"/>
    <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 60 61 62 63 64 65 66 67 68 69 70 71 72 74 75 76 77 78 79 80 82 83 84 85 86 87 88"/>
    <Unknown index="27" dependencies="5 6 7 8 42 43 46 47 82 83 84 85 86 87 88"/>
    <Unknown index="28" dependencies="5 6 7 8 44 45 48 49 82 83 84 85 86 87 88"/>
    <Unknown index="29" dependencies="61 65 67 68 74"/>
    <Unknown index="30" dependencies="10 42 43 44 45 46 47 48 49 60 61 62 63 64 65 66 67 68 69 70 74"/>
    <Unknown index="31" dependencies="9 10 34 35 36 37 38 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79"/>
    <Unknown index="32" dependencies="9 10 34 35 36 37 38 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79"/>
    <Unknown index="33" dependencies="34 50 51 52 53 54 60 61 62 63 64 65 66 67 68 74 79"/>
    <Unknown index="81" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 60 61 62 63 64 65 66 67 68 69 70 71 72 74 75 76 77 78 79 80 82 83 84 85 86 87 88"/>
  </InitialUnknowns>
</ModelStructure>
</fmiModelDescription>
