<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="DriveCycle"
  guid="@GUID@"
  description="Driving-cycle source: speed, acceleration, road slope, manual gear and distance of a built-in regulatory cycle (NEDC, WLTC class 3b, FTP-75, UDDS, HWFET) or of a user CSV file. Speed is linear between table points; the acceleration is the slope of the current segment."
  version="0.1.0"
  generationTool="powernet-fmus"
  generationDateAndTime="@GENERATION_DATE_AND_TIME@"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="DriveCycle"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>

  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <SimpleType name="CycleKind" description="Driving cycle">
      <Enumeration>
        <Item name="NEDC" value="1" description="NEDC (UN ECE R83/R101), 1180 s, 11.01 km, with the regulation's manual gear schedule"/>
        <Item name="WLTC_3b" value="2" description="WLTC class 3b (UN GTR 15), 1800 s, 23.27 km"/>
        <Item name="FTP_75" value="3" description="FTP-75 without the soak (40 CFR 86 App. I), 1874 s, 17.77 km"/>
        <Item name="UDDS" value="4" description="UDDS / FTP-72, 1369 s, 11.99 km"/>
        <Item name="HWFET" value="5" description="HWFET, 765 s, 16.51 km"/>
        <Item name="file" value="6" description="The CSV file named by cycle_file"/>
        <Item name="mountain_trip" value="8" description="The mountain trip of thesis 5.3: the first 585 s of the NEDC at +3 degrees, then 513 s at 32 km/h at -3 degrees, 1098 s"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: the simulation goes on, but a value was held or clamped"/>
    <Category name="logStatusError" description="Errors: the call failed (wrong state, bad argument, unusable data); always reported"/>
    <Category name="logStatusFatal" description="Fatal errors: the instance cannot be used any more; always reported"/>
    <Category name="logCalls" description="Every fmi2 function call"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1180" stepSize="1"/>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="cycle" valueReference="0" causality="parameter" variability="fixed"
      description="Driving cycle to play">
      <Enumeration declaredType="CycleKind" start="1"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="cycle_file" valueReference="0" causality="parameter" variability="fixed"
      description="CSV of the cycle when cycle = file: columns time_s and speed_mps (or speed_kmh), optional slope_rad (or grade) and gear; an absolute path, or relative to the FMU's resources folder">
      <String start=""/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="v" valueReference="0" causality="output" variability="continuous"
      description="Vehicle speed v">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="a" valueReference="1" causality="output" variability="continuous"
      description="Acceleration dv/dt: slope of the speed segment that starts at or before the current time">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="alpha" valueReference="2" causality="output" variability="continuous"
      description="Road slope angle alpha, positive uphill (thesis eq. 2.5)">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="gear" valueReference="1" causality="output" variability="discrete"
      description="Manual gear of the cycle's schedule (1..5), 0 for neutral or where the cycle prescribes none">
      <Integer/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="distance" valueReference="3" causality="output" variability="continuous"
      description="Distance driven since the start of the cycle">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="t_end" valueReference="4" causality="calculatedParameter" variability="fixed"
      description="End time of the cycle (use it as stop time)">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="distance_total" valueReference="5" causality="calculatedParameter" variability="fixed"
      description="Length of the whole cycle">
      <Real unit="m"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
