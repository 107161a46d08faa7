<?xml version="1.0" encoding="UTF-8"?>
<!-- Counter.fmu, a test FMU that ends the simulation at end_time (crates/counter-fmu): the same
     variable table as the Rust one in crates/counter-fmu/src/lib.rs, which tests/description.rs
     checks against this file. -->
<fmiModelDescription fmiVersion="2.0" modelName="Counter" guid="{counter-test-model}"
  description="Counts whole periods and ends the simulation at end_time (fmi2Discard with fmi2Terminated; FMI 3.0 terminateSimulation)"
  author="rigid-flexible arm co-simulation project" version="0.1.0" generationTool="hand-written" variableNamingConvention="flat" numberOfEventIndicators="0">
<CoSimulation modelIdentifier="Counter" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
<LogCategories>
  <Category name="logStatusError" description="errors: always reported"/>
  <Category name="logStatusWarning" description="warnings"/>
  <Category name="logCalls" description="every FMI call (debug)"/>
</LogCategories>
<DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.2"/>
<ModelVariables>
  <ScalarVariable name="period" valueReference="0" description="the counted period" causality="parameter" variability="fixed" initial="exact">
    <Real min="1e-06" start="1.0"/>
  </ScalarVariable>
  <ScalarVariable name="end_time" valueReference="1" description="the time at which the FMU ends the simulation" causality="parameter" variability="fixed" initial="exact">
    <Real start="9.0"/>
  </ScalarVariable>
  <ScalarVariable name="counter" valueReference="0" description="whole periods since t = 0" causality="output" variability="discrete" initial="calculated">
    <Integer/>
  </ScalarVariable>
  <ScalarVariable name="level" valueReference="2" description="the counter as a Real" causality="output" variability="discrete" initial="calculated">
    <Real/>
  </ScalarVariable>
</ModelVariables>
<ModelStructure>
  <Outputs>
    <Unknown index="3" dependencies=""/>
    <Unknown index="4" dependencies=""/>
  </Outputs>
  <InitialUnknowns>
    <Unknown index="3" dependencies=""/>
    <Unknown index="4" dependencies=""/>
  </InitialUnknowns>
</ModelStructure>
</fmiModelDescription>
