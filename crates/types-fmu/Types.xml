<?xml version="1.0" encoding="UTF-8"?>
<!-- Types: a test FMU of every FMI 3.0 type but Clock (crates/types-fmu/src/model.rs says what
     each output is). Hand-written FMI 3.0; not converted from an FMI 2.0 description. -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Types"
  description="A variable of every FMI 3.0 type but Clock, an Enumeration, arrays and a resource file: each output is its input moved by the number of completed steps"
  generationTool="flexarm types-fmu"
  instantiationToken="{7f1c2a9e-3b4d-4e5f-8a6b-9c0d1e2f3a4b}"
  variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Types" canHandleVariableCommunicationStepSize="true"/>
  <TypeDefinitions>
    <EnumerationType name="Option">
      <Item name="one" value="1"/>
      <Item name="two" value="2"/>
      <Item name="three" value="3"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Messages that are no error"/>
    <Category name="logStatusError" description="Errors"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float32 name="Float32_input" valueReference="1" causality="input" start="0.5"/>
    <Float32 name="Float32_output" valueReference="2" causality="output"/>
    <Float64 name="Float64_input" valueReference="3" causality="input" start="0.25"/>
    <Float64 name="Float64_output" valueReference="4" causality="output"/>
    <Int8 name="Int8_input" valueReference="5" causality="input" start="-100"/>
    <Int8 name="Int8_output" valueReference="6" causality="output"/>
    <UInt8 name="UInt8_input" valueReference="7" causality="input" start="200"/>
    <UInt8 name="UInt8_output" valueReference="8" causality="output"/>
    <Int16 name="Int16_input" valueReference="9" causality="input" start="-30000"/>
    <Int16 name="Int16_output" valueReference="10" causality="output"/>
    <UInt16 name="UInt16_input" valueReference="11" causality="input" start="60000"/>
    <UInt16 name="UInt16_output" valueReference="12" causality="output"/>
    <Int32 name="Int32_input" valueReference="13" causality="input" start="-2000000000"/>
    <Int32 name="Int32_output" valueReference="14" causality="output"/>
    <UInt32 name="UInt32_input" valueReference="15" causality="input" start="4000000000"/>
    <UInt32 name="UInt32_output" valueReference="16" causality="output"/>
    <Int64 name="Int64_input" valueReference="17" causality="input" start="-9000000000000000000"/>
    <Int64 name="Int64_output" valueReference="18" causality="output"/>
    <UInt64 name="UInt64_input" valueReference="19" causality="input" start="18446744073709551610"/>
    <UInt64 name="UInt64_output" valueReference="20" causality="output"/>
    <Boolean name="Boolean_input" valueReference="21" causality="input" start="false"/>
    <Boolean name="Boolean_output" valueReference="22" causality="output"/>
    <String name="String_input" valueReference="23" causality="input"><Start value="hello"/></String>
    <String name="String_output" valueReference="24" causality="output"/>
    <Binary name="Binary_input" valueReference="25" causality="input"><Start value="666f6f"/></Binary>
    <Binary name="Binary_output" valueReference="26" causality="output"/>
    <Enumeration name="Enumeration_input" declaredType="Option" valueReference="27" causality="input" start="1"/>
    <Enumeration name="Enumeration_output" declaredType="Option" valueReference="28" causality="output"/>
    <String name="String_parameter" valueReference="29" causality="parameter" variability="fixed"><Start value="p"/></String>
    <UInt64 name="n" valueReference="30" causality="structuralParameter" variability="fixed" start="3"/>
    <Float64 name="Float64_array_input" valueReference="31" causality="input" start="1 2 3"><Dimension start="3"/></Float64>
    <Float64 name="Float64_array_output" valueReference="32" causality="output"><Dimension valueReference="30"/></Float64>
    <Int32 name="Int32_matrix_output" valueReference="33" causality="output"><Dimension start="2"/><Dimension start="3"/></Int32>
    <String name="resource_text" valueReference="34" causality="output" variability="discrete" description="The first line of resources/greeting.txt"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="1"/>
    <Output valueReference="4" dependencies="3"/>
    <Output valueReference="6" dependencies="5"/>
    <Output valueReference="8" dependencies="7"/>
    <Output valueReference="10" dependencies="9"/>
    <Output valueReference="12" dependencies="11"/>
    <Output valueReference="14" dependencies="13"/>
    <Output valueReference="16" dependencies="15"/>
    <Output valueReference="18" dependencies="17"/>
    <Output valueReference="20" dependencies="19"/>
    <Output valueReference="22" dependencies="21"/>
    <Output valueReference="24" dependencies="23 29"/>
    <Output valueReference="26" dependencies="25"/>
    <Output valueReference="28" dependencies="27"/>
    <Output valueReference="32" dependencies="31"/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="34" dependencies=""/>
    <InitialUnknown valueReference="2" dependencies="1"/>
    <InitialUnknown valueReference="4" dependencies="3"/>
    <InitialUnknown valueReference="6" dependencies="5"/>
    <InitialUnknown valueReference="8" dependencies="7"/>
    <InitialUnknown valueReference="10" dependencies="9"/>
    <InitialUnknown valueReference="12" dependencies="11"/>
    <InitialUnknown valueReference="14" dependencies="13"/>
    <InitialUnknown valueReference="16" dependencies="15"/>
    <InitialUnknown valueReference="18" dependencies="17"/>
    <InitialUnknown valueReference="20" dependencies="19"/>
    <InitialUnknown valueReference="22" dependencies="21"/>
    <InitialUnknown valueReference="24" dependencies="23 29"/>
    <InitialUnknown valueReference="26" dependencies="25"/>
    <InitialUnknown valueReference="28" dependencies="27"/>
    <InitialUnknown valueReference="32" dependencies="31"/>
    <InitialUnknown valueReference="33" dependencies=""/>
    <InitialUnknown valueReference="34" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
