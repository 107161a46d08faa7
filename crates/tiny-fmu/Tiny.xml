<?xml version="1.0" encoding="UTF-8"?>
<!-- Tiny.fmu, the slave layer's test model as an FMU (crates/tiny-fmu): the same variable table as
     the Rust one in crates/tiny-fmu/src/model.rs, which tests/description.rs checks against this
     file. An integrator x' = k (u - x) with y = gain x, integrated exactly over each step. -->
<fmiModelDescription fmiVersion="2.0" modelName="Tiny" guid="{tiny-test-model}"
  description="The FMI layer's test model: an integrator x' = k (u - x), y = gain x, with one variable of each kind"
  author="rigid-flexible arm co-simulation project" version="0.1.0" generationTool="hand-written" variableNamingConvention="flat" numberOfEventIndicators="0">
<ModelExchange modelIdentifier="Tiny" needsExecutionTool="false" completedIntegratorStepNotNeeded="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
<CoSimulation modelIdentifier="Tiny" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
<LogCategories>
  <Category name="logStatusError" description="errors: always reported"/>
  <Category name="logStatusWarning" description="warnings"/>
  <Category name="logCalls" description="every FMI call (debug)"/>
</LogCategories>
<DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.01"/>
<ModelVariables>
  <ScalarVariable name="u" valueReference="0" description="input the state follows" causality="input" variability="continuous">
    <Real min="-100.0" max="100.0" start="0.0"/>
  </ScalarVariable>
  <ScalarVariable name="k" valueReference="1" description="rate of the integrator" causality="parameter" variability="fixed" initial="exact">
    <Real min="0.0" start="2.0"/>
  </ScalarVariable>
  <ScalarVariable name="gain" valueReference="2" description="output gain" causality="parameter" variability="tunable" initial="exact">
    <Real start="1.0"/>
  </ScalarVariable>
  <ScalarVariable name="x" valueReference="3" description="state" causality="output" variability="continuous" initial="calculated">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="y" valueReference="4" description="gain x" causality="output" variability="continuous" initial="calculated">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="tau" valueReference="5" description="time constant 1 / k" causality="calculatedParameter" variability="fixed" initial="calculated">
    <Real/>
  </ScalarVariable>
  <ScalarVariable name="order" valueReference="0" description="an Integer parameter" causality="parameter" variability="fixed" initial="exact">
    <Integer min="1" max="3" start="1"/>
  </ScalarVariable>
  <ScalarVariable name="positive" valueReference="0" description="x > 0" causality="output" variability="discrete" initial="calculated">
    <Boolean/>
  </ScalarVariable>
  <ScalarVariable name="label" valueReference="0" description="a String parameter" causality="parameter" variability="fixed" initial="exact">
    <String start="tiny"/>
  </ScalarVariable>
  <ScalarVariable name="der(x)" valueReference="6" description="k (u - x)" causality="local" variability="continuous" initial="calculated">
    <Real derivative="4"/>
  </ScalarVariable>
</ModelVariables>
<ModelStructure>
  <Outputs>
    <Unknown index="4" dependencies=""/>
    <Unknown index="5" dependencies=""/>
    <Unknown index="8" dependencies=""/>
  </Outputs>
  <Derivatives>
    <Unknown index="10" dependencies="1 4"/>
  </Derivatives>
  <InitialUnknowns>
    <Unknown index="4" dependencies=""/>
    <Unknown index="5" dependencies="3"/>
    <Unknown index="6" dependencies="2"/>
    <Unknown index="8" dependencies=""/>
    <Unknown index="10" dependencies="1 2"/>
  </InitialUnknowns>
</ModelStructure>
</fmiModelDescription>
