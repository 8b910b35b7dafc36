<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="SeriesHevDynamicPlant"
  guid="@GUID@"
  description="Forward (dynamic) plant of a series HEV (thesis 2.2 and 3.1.1, Table 4.1): a driver (PI with feed-forward) follows the cycle on MG2 with rotor inertia and torque response, compliant drive shafts, front wheels with magic-formula tire slip and the chassis (2.16)-(2.18); the 50 kW engine-generator set with its inertias, cranking, firing and a speed loop on the e-line; a NiMH impedance battery (2.2.2) and the loads on the bus. The same signals and parameters as SeriesHevPlant: setpoints engine_on, P_em1 (the set's mechanical power), P_em2 (MG2's largest recovery in braking) and P_L_set (flexible loads); P_d is the driver's power request for the coming step. Models, parameters and sources: docs/dynamic.md."
  version="0.1.0"
  generationTool="powernet-fmus"
  generationDateAndTime="@GENERATION_DATE_AND_TIME@"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="SeriesHevDynamicPlant"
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
    <Unit name="1"/>
    <Unit name="1/W"><BaseUnit kg="-1" m="-2" s="3"/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="1/s2"><BaseUnit s="-2"/></Unit>
    <Unit name="A"><BaseUnit A="1"/></Unit>
    <Unit name="J"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N.m.s/rad"><BaseUnit kg="1" m="2" s="-1" rad="-1"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="W"><BaseUnit kg="1" m="2" s="-3"/></Unit>
    <Unit name="g"><BaseUnit kg="1" factor="0.001"/></Unit>
    <Unit name="g/s"><BaseUnit kg="1" s="-1" factor="0.001"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="m2"><BaseUnit m="2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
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
        <Item name="external" value="7" description="Speed, acceleration, slope and gear from the inputs v_ext, a_ext, alpha_ext, gear_ext"/>
        <Item name="mountain_trip" value="8" description="The mountain trip of thesis 5.3: the first 585 s of the NEDC at +3 degrees, then 513 s at 32 km/h at -3 degrees, 1098 s"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: clamped setpoints (the first ones and a count), unmet demand, a cycle past its end"/>
    <Category name="logStatusError" description="Errors: the call failed (wrong state, bad argument, unusable data or parameters); always reported"/>
    <Category name="logStatusFatal" description="Fatal errors: the instance cannot be used any more; always reported"/>
    <Category name="logCalls" description="Every fmi2 function call"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1180" stepSize="1"/>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="cycle" valueReference="0" causality="parameter" variability="fixed"
      description="Driving cycle; external: speed, acceleration, slope and gear come from the inputs v_ext, a_ext, alpha_ext, gear_ext">
      <Enumeration declaredType="CycleKind" start="1"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="cycle_file" valueReference="0" causality="parameter" variability="fixed"
      description="CSV of the cycle when cycle = file (columns time_s and speed_mps or speed_kmh, optional slope_rad or grade, gear); absolute, or relative to the resources folder">
      <String start=""/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="SOE_0" valueReference="0" causality="parameter" variability="fixed"
      description="Initial state of energy SOE(0) as a fraction (2.12)">
      <Real unit="1" min="0" max="1" start="0.75"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="external_gear" valueReference="0" causality="parameter" variability="fixed"
      description="In external mode: whether gear_ext is the gear (true) or the plant chooses it (false); built-in and CSV cycles without a gear schedule always use the plant choice (highest gear at or above 1200 rpm within 90 % of the maximum torque); ignored without a gearbox">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="flexible_loads" valueReference="1" causality="parameter" variability="fixed"
      description="Whether the load power follows the input P_L_set within [P_L_min, P_L_max] (PDM, 6.13); otherwise P_L = P_L_base">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="m" valueReference="1" causality="parameter" variability="fixed"
      description="Vehicle mass m (Table 2.1)">
      <Real unit="kg" min="0.001" start="1400"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="A_d" valueReference="2" causality="parameter" variability="fixed"
      description="Frontal area A_d (Table 2.1)">
      <Real unit="m2" min="0" start="2.0"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="C_d" valueReference="3" causality="parameter" variability="fixed"
      description="Air drag coefficient C_d (Table 2.1)">
      <Real unit="1" min="0" start="0.3"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="C_r" valueReference="4" causality="parameter" variability="fixed"
      description="Rolling resistance coefficient C_r (Table 2.1)">
      <Real unit="1" min="0" start="0.015"/>
    </ScalarVariable>
    <!-- 10 --><ScalarVariable name="rho" valueReference="5" causality="parameter" variability="fixed"
      description="Air density rho (Table 2.1)">
      <Real unit="kg/m3" min="0" start="1.2"/>
    </ScalarVariable>
    <!-- 11 --><ScalarVariable name="g" valueReference="6" causality="parameter" variability="fixed"
      description="Gravity g (Table 2.1)">
      <Real unit="m/s2" min="0" start="9.8"/>
    </ScalarVariable>
    <!-- 12 --><ScalarVariable name="w_r" valueReference="7" causality="parameter" variability="fixed"
      description="Wheel radius w_r (Table 2.1)">
      <Real unit="m" min="0.001" start="0.3"/>
    </ScalarVariable>
    <!-- 13 --><ScalarVariable name="f_r" valueReference="8" causality="parameter" variability="fixed"
      description="Final drive ratio f_r (Table 2.1)">
      <Real unit="1" min="0.001" start="4.0"/>
    </ScalarVariable>
    <!-- 14 --><ScalarVariable name="P_m_max" valueReference="9" causality="parameter" variability="fixed"
      description="Maximum engine power: the ADVISOR Saturn 1.9 L map scaled in torque to it (Table 4.1)">
      <Real unit="W" min="1000.0" max="1000000.0" start="50000.0"/>
    </ScalarVariable>
    <!-- 15 --><ScalarVariable name="eta_g" valueReference="10" causality="parameter" variability="fixed"
      description="Generator efficiency eta_g (3.5)">
      <Real unit="1" min="0.001" max="1" start="0.9"/>
    </ScalarVariable>
    <!-- 16 --><ScalarVariable name="P_g_max" valueReference="11" causality="parameter" variability="fixed"
      description="Generator maximum mechanical input power (Table 4.1)">
      <Real unit="W" min="0" start="50000.0"/>
    </ScalarVariable>
    <!-- 17 --><ScalarVariable name="eta_mm2" valueReference="12" causality="parameter" variability="fixed"
      description="MG2 motor-mode efficiency eta_mm (2.7), (2.9)">
      <Real unit="1" min="0.001" max="1" start="0.8"/>
    </ScalarVariable>
    <!-- 18 --><ScalarVariable name="eta_gm2" valueReference="13" causality="parameter" variability="fixed"
      description="MG2 generator-mode efficiency eta_gm (2.8), (2.9)">
      <Real unit="1" min="0.001" max="1" start="0.8"/>
    </ScalarVariable>
    <!-- 19 --><ScalarVariable name="P_em2_min" valueReference="14" causality="parameter" variability="fixed"
      description="MG2 least mechanical power (most motoring) P_em,min (2.10)">
      <Real unit="W" max="0" start="-50000.0"/>
    </ScalarVariable>
    <!-- 20 --><ScalarVariable name="P_em2_max" valueReference="15" causality="parameter" variability="fixed"
      description="MG2 largest mechanical power (most generating) P_em,max (2.10)">
      <Real unit="W" min="0" start="50000.0"/>
    </ScalarVariable>
    <!-- 21 --><ScalarVariable name="E_cap" valueReference="16" causality="parameter" variability="fixed"
      description="Battery energy capacity E_cap (2.12), (4.1)">
      <Real unit="J" min="1" start="4000000.0"/>
    </ScalarVariable>
    <!-- 22 --><ScalarVariable name="eta_plus" valueReference="17" causality="parameter" variability="fixed"
      description="Battery charge efficiency eta+ (2.13); eta_bat = eta+ eta- = 0.85 split evenly">
      <Real unit="1" min="0.001" max="1" start="0.9219544457292888"/>
    </ScalarVariable>
    <!-- 23 --><ScalarVariable name="eta_minus" valueReference="18" causality="parameter" variability="fixed"
      description="Battery discharge efficiency eta- (2.13)">
      <Real unit="1" min="0.001" max="1" start="0.9219544457292888"/>
    </ScalarVariable>
    <!-- 24 --><ScalarVariable name="beta" valueReference="19" causality="parameter" variability="fixed"
      description="Quadratic battery loss coefficient beta (2.15)">
      <Real unit="1/W" min="0" start="0.0"/>
    </ScalarVariable>
    <!-- 25 --><ScalarVariable name="P_b_min" valueReference="20" causality="parameter" variability="fixed"
      description="Least battery terminal power (most discharge) P_b,min (3.67)">
      <Real unit="W" max="0" start="-50000.0"/>
    </ScalarVariable>
    <!-- 26 --><ScalarVariable name="P_b_max" valueReference="21" causality="parameter" variability="fixed"
      description="Largest battery terminal power (most charge) P_b,max (3.67)">
      <Real unit="W" min="0" start="50000.0"/>
    </ScalarVariable>
    <!-- 27 --><ScalarVariable name="SOE_min" valueReference="22" causality="parameter" variability="fixed"
      description="Lower SOE limit (fraction)">
      <Real unit="1" min="0" max="1" start="0.0"/>
    </ScalarVariable>
    <!-- 28 --><ScalarVariable name="SOE_max" valueReference="23" causality="parameter" variability="fixed"
      description="Upper SOE limit (fraction)">
      <Real unit="1" min="0" max="1" start="1.0"/>
    </ScalarVariable>
    <!-- 29 --><ScalarVariable name="P_L_base" valueReference="24" causality="parameter" variability="fixed"
      description="Electric load power P_L when loads are not flexible (Table 4.1)">
      <Real unit="W" min="0" start="645.0"/>
    </ScalarVariable>
    <!-- 30 --><ScalarVariable name="P_L_min" valueReference="25" causality="parameter" variability="fixed"
      description="Least power of a flexible load P_L,min (6.13)">
      <Real unit="W" min="0" start="645.0"/>
    </ScalarVariable>
    <!-- 31 --><ScalarVariable name="P_L_max" valueReference="26" causality="parameter" variability="fixed"
      description="Most power of a flexible load P_L,max (6.13)">
      <Real unit="W" min="0" start="645.0"/>
    </ScalarVariable>
    <!-- 32 --><ScalarVariable name="regen_fraction" valueReference="27" causality="parameter" variability="fixed"
      description="Share of a braking demand the powertrain may take; the rest goes to the friction brakes (3.49), (3.72)">
      <Real unit="1" min="0" max="1" start="0.6"/>
    </ScalarVariable>
    <!-- 33 --><ScalarVariable name="engine_on" valueReference="2" causality="input" variability="discrete"
      description="Engine running S (3.11)">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 34 --><ScalarVariable name="P_em1" valueReference="28" causality="input" variability="continuous"
      description="Engine-generator mechanical power P_m = P_mg setpoint (3.5), generator-positive">
      <Real unit="W" start="0.0"/>
    </ScalarVariable>
    <!-- 35 --><ScalarVariable name="P_em2" valueReference="29" causality="input" variability="continuous"
      description="MG2 mechanical power P_em setpoint (3.2); used in braking (regeneration), MG2 follows the traction demand">
      <Real unit="W" start="0.0"/>
    </ScalarVariable>
    <!-- 36 --><ScalarVariable name="P_L_set" valueReference="30" causality="input" variability="continuous"
      description="Flexible load power setpoint P_L (6.43); used when flexible_loads is true">
      <Real unit="W" start="645.0"/>
    </ScalarVariable>
    <!-- 37 --><ScalarVariable name="v_ext" valueReference="31" causality="input" variability="continuous"
      description="Vehicle speed when cycle = external">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 38 --><ScalarVariable name="a_ext" valueReference="32" causality="input" variability="continuous"
      description="Acceleration when cycle = external (held over the step: v rises by a_ext h)">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 39 --><ScalarVariable name="alpha_ext" valueReference="33" causality="input" variability="continuous"
      description="Road slope when cycle = external">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 40 --><ScalarVariable name="gear_ext" valueReference="1" causality="input" variability="discrete"
      description="Manual gear when cycle = external (0 neutral)">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 41 --><ScalarVariable name="v" valueReference="34" causality="output" variability="continuous"
      description="Vehicle speed v at the communication point">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 42 --><ScalarVariable name="a" valueReference="35" causality="output" variability="continuous"
      description="Acceleration at the communication point (slope of the current speed segment)">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 43 --><ScalarVariable name="alpha" valueReference="36" causality="output" variability="continuous"
      description="Road slope alpha (2.5)">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 44 --><ScalarVariable name="P_d" valueReference="37" causality="output" variability="continuous"
      description="Drive-train power demand at the communication point P_d = v F_d (2.6), (3.1)">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 45 --><ScalarVariable name="w_d" valueReference="38" causality="output" variability="continuous"
      description="Speed at the drive-train side of the machines w_d (2.3): wheel speed through the final drive and the engaged gear">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 46 --><ScalarVariable name="gear" valueReference="2" causality="output" variability="discrete"
      description="Engaged gear (0 neutral)">
      <Integer />
    </ScalarVariable>
    <!-- 47 --><ScalarVariable name="P_L" valueReference="39" causality="output" variability="continuous"
      description="Electric load power demand P_L">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 48 --><ScalarVariable name="SOE" valueReference="40" causality="output" variability="continuous"
      description="State of energy SOE = E_s/E_cap as a fraction (2.12)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 49 --><ScalarVariable name="distance" valueReference="41" causality="output" variability="continuous"
      description="Distance driven">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 50 --><ScalarVariable name="m_fuel" valueReference="42" causality="output" variability="continuous"
      description="Fuel used m_fuel">
      <Real unit="g"/>
    </ScalarVariable>
    <!-- 51 --><ScalarVariable name="fuel_rate" valueReference="43" causality="output" variability="continuous"
      description="Fuel rate over the last step">
      <Real unit="g/s"/>
    </ScalarVariable>
    <!-- 52 --><ScalarVariable name="engine_running" valueReference="3" causality="output" variability="discrete"
      description="Whether the engine ran in the last step">
      <Boolean />
    </ScalarVariable>
    <!-- 53 --><ScalarVariable name="P_m" valueReference="44" causality="output" variability="continuous"
      description="Engine power P_m over the last step">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 54 --><ScalarVariable name="tau_m" valueReference="45" causality="output" variability="continuous"
      description="Engine torque tau_m over the last step">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- 55 --><ScalarVariable name="w_m" valueReference="46" causality="output" variability="continuous"
      description="Engine speed over the last step">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 56 --><ScalarVariable name="P_em1_act" valueReference="47" causality="output" variability="continuous"
      description="Machine 1 mechanical power applied over the last step (after clamping)">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 57 --><ScalarVariable name="P_em2_act" valueReference="48" causality="output" variability="continuous"
      description="Machine 2 mechanical power applied over the last step (after clamping)">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 58 --><ScalarVariable name="P_e1" valueReference="49" causality="output" variability="continuous"
      description="Machine 1 electric power over the last step (2.9)">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 59 --><ScalarVariable name="P_e2" valueReference="50" causality="output" variability="continuous"
      description="Machine 2 electric power over the last step (2.9)">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 60 --><ScalarVariable name="P_b" valueReference="51" causality="output" variability="continuous"
      description="Battery terminal power P_b over the last step (charging positive)">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 61 --><ScalarVariable name="P_s" valueReference="52" causality="output" variability="continuous"
      description="Net internal battery power P_s over the last step (2.11)">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 62 --><ScalarVariable name="E_s" valueReference="53" causality="output" variability="continuous"
      description="Stored battery energy E_s (2.11)">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 63 --><ScalarVariable name="P_brake" valueReference="54" causality="output" variability="continuous"
      description="Friction-brake power over the last step">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 64 --><ScalarVariable name="P_unmet" valueReference="55" causality="output" variability="continuous"
      description="Traction power not delivered over the last step">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 65 --><ScalarVariable name="clamp_count" valueReference="3" causality="output" variability="discrete"
      description="Number of setpoints and limits clamped so far">
      <Integer />
    </ScalarVariable>
    <!-- 66 --><ScalarVariable name="ledger.E_fuel" valueReference="56" causality="output" variability="continuous"
      description="Fuel chemical energy h_f m_fuel (h_f = 44.5 kJ/g)">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 67 --><ScalarVariable name="ledger.W_m" valueReference="57" causality="output" variability="continuous"
      description="Engine shaft work">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 68 --><ScalarVariable name="ledger.E_engine_loss" valueReference="58" causality="output" variability="continuous"
      description="Engine losses E_fuel - W_m">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 69 --><ScalarVariable name="ledger.E_clutch_loss" valueReference="59" causality="output" variability="continuous"
      description="Clutch slip losses">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 70 --><ScalarVariable name="ledger.E_machine_loss" valueReference="60" causality="output" variability="continuous"
      description="Losses of machines, generator and alternator">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 71 --><ScalarVariable name="ledger.E_battery_loss" valueReference="61" causality="output" variability="continuous"
      description="Battery losses">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 72 --><ScalarVariable name="ledger.dE_s" valueReference="62" causality="output" variability="continuous"
      description="Change of stored battery energy">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 73 --><ScalarVariable name="ledger.E_loads" valueReference="63" causality="output" variability="continuous"
      description="Electric load energy">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 74 --><ScalarVariable name="ledger.E_inertia" valueReference="64" causality="output" variability="continuous"
      description="Wheel work for inertia">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 75 --><ScalarVariable name="ledger.E_aero" valueReference="65" causality="output" variability="continuous"
      description="Wheel work against air drag">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 76 --><ScalarVariable name="ledger.E_roll" valueReference="66" causality="output" variability="continuous"
      description="Wheel work against rolling resistance">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 77 --><ScalarVariable name="ledger.E_slope" valueReference="67" causality="output" variability="continuous"
      description="Wheel work against the slope">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 78 --><ScalarVariable name="ledger.E_brake" valueReference="68" causality="output" variability="continuous"
      description="Friction-brake energy">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 79 --><ScalarVariable name="ledger.E_unmet" valueReference="69" causality="output" variability="continuous"
      description="Traction energy demanded but not delivered">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 80 --><ScalarVariable name="ledger.E_unmet_load" valueReference="70" causality="output" variability="continuous"
      description="Load energy demanded but not supplied">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 81 --><ScalarVariable name="ledger.residual" valueReference="71" causality="output" variability="continuous"
      description="Energy balance residual relative to the largest flow (closes to about 1e-15)">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 82 --><ScalarVariable name="v_ref" valueReference="72" causality="output" variability="continuous"
      description="Reference speed of the cycle at the communication point">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 83 --><ScalarVariable name="v_error" valueReference="73" causality="output" variability="continuous"
      description="Speed tracking error v - v_ref">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 84 --><ScalarVariable name="U_b" valueReference="74" causality="output" variability="continuous"
      description="Battery terminal voltage at the end of the last step">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- 85 --><ScalarVariable name="I_b" valueReference="75" causality="output" variability="continuous"
      description="Battery terminal current of the last step, charging positive">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- 86 --><ScalarVariable name="SOC" valueReference="76" causality="output" variability="continuous"
      description="Battery state of charge">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 87 --><ScalarVariable name="ledger.E_gear_loss" valueReference="77" causality="output" variability="continuous"
      description="Gearbox and final-drive losses: 0, the single reduction gear of the series HEV is lossless in this model">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 88 --><ScalarVariable name="ledger.E_shaft_loss" valueReference="78" causality="output" variability="continuous"
      description="Drive-shaft damper loss">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 89 --><ScalarVariable name="ledger.E_tire_loss" valueReference="79" causality="output" variability="continuous"
      description="Tire slip energy, the integral of F_x (w_r omega_w - v)">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 90 --><ScalarVariable name="ledger.dE_cap" valueReference="80" causality="output" variability="continuous"
      description="Change of the energy in the battery model capacitors">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 91 --><ScalarVariable name="chassis.J_w" valueReference="81" causality="parameter" variability="fixed"
      description="Inertia of the two front (driven) wheels J_w (2.16): ADVISOR WH_PRIUS_JPN, 82 kg of wheels and tires as uniform discs at w_r = 0.3 m; docs/dynamic.md">
      <Real unit="kg.m2" start="1.85"/>
    </ScalarVariable>
    <!-- 92 --><ScalarVariable name="chassis.J_r" valueReference="82" causality="parameter" variability="fixed"
      description="Inertia of the two rear wheels J_r, in the equivalent mass m + J_r/w_r^2 (2.18): as J_w; docs/dynamic.md">
      <Real unit="kg.m2" start="1.85"/>
    </ScalarVariable>
    <!-- 93 --><ScalarVariable name="chassis.k_s" valueReference="83" causality="parameter" variability="fixed"
      description="Torsional stiffness of the drive shafts k_s: two half shafts of 7500 N.m/rad, typical of a passenger car (our choice); docs/dynamic.md">
      <Real unit="N.m/rad" start="15000.0"/>
    </ScalarVariable>
    <!-- 94 --><ScalarVariable name="chassis.d_s" valueReference="84" causality="parameter" variability="fixed"
      description="Torsional damping of the drive shafts d_s: a weak damper (our choice); docs/dynamic.md">
      <Real unit="N.m.s/rad" start="50.0"/>
    </ScalarVariable>
    <!-- 95 --><ScalarVariable name="chassis.x_f" valueReference="85" causality="parameter" variability="fixed"
      description="Front axle's static share of the weight x_f, the driven wheels' normal force (front-wheel drive; our choice); docs/dynamic.md">
      <Real unit="1" start="0.6"/>
    </ScalarVariable>
    <!-- 96 --><ScalarVariable name="tire.B" valueReference="86" causality="parameter" variability="fixed"
      description="Magic formula stiffness factor B (2.17): least squares on ADVISOR's WH_PRIUS_JPN slip table with C = 1.65; docs/dynamic.md">
      <Real unit="1" start="9.0"/>
    </ScalarVariable>
    <!-- 97 --><ScalarVariable name="tire.C" valueReference="87" causality="parameter" variability="fixed"
      description="Magic formula shape factor C: Pacejka's typical value for the longitudinal force (the ADVISOR table ends below the peak); docs/dynamic.md">
      <Real unit="1" start="1.65"/>
    </ScalarVariable>
    <!-- 98 --><ScalarVariable name="tire.D" valueReference="88" causality="parameter" variability="fixed"
      description="Magic formula peak factor D, the largest friction coefficient: fitted with B; docs/dynamic.md">
      <Real unit="1" start="1.095"/>
    </ScalarVariable>
    <!-- 99 --><ScalarVariable name="tire.E" valueReference="89" causality="parameter" variability="fixed"
      description="Magic formula curvature factor E, within [0, 1]: fitted with B; docs/dynamic.md">
      <Real unit="1" start="0.85"/>
    </ScalarVariable>
    <!-- 100 --><ScalarVariable name="tire.sigma" valueReference="90" causality="parameter" variability="fixed"
      description="Relaxation length sigma of the transient tire slip (our choice, inside Pacejka's 0.1-0.5 m for a passenger-car tire); docs/dynamic.md">
      <Real unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- 101 --><ScalarVariable name="driver.T_p" valueReference="91" causality="parameter" variability="fixed"
      description="Driver's feed-forward preview time T_p: one cycle sample ahead (our choice); docs/dynamic.md">
      <Real unit="s" start="1.0"/>
    </ScalarVariable>
    <!-- 102 --><ScalarVariable name="driver.k_p" valueReference="92" causality="parameter" variability="fixed"
      description="Driver's proportional gain per kg of equivalent mass k_p, K_P = k_p m_eq: a speed-error time constant of 0.5 s (our choice; the thesis' driver studies are not listed); docs/dynamic.md">
      <Real unit="1/s" start="2.0"/>
    </ScalarVariable>
    <!-- 103 --><ScalarVariable name="driver.k_i" valueReference="93" causality="parameter" variability="fixed"
      description="Driver's integral gain per kg of equivalent mass k_i, K_I = k_i m_eq: critically damped with k_p (our choice); docs/dynamic.md">
      <Real unit="1/s2" start="0.5"/>
    </ScalarVariable>
    <!-- 104 --><ScalarVariable name="engine.T_e" valueReference="94" causality="parameter" variability="fixed"
      description="Time constant of the engine torque T_e: manifold filling of an SI engine (our choice); docs/dynamic.md">
      <Real unit="s" start="0.1"/>
    </ScalarVariable>
    <!-- 105 --><ScalarVariable name="engine.J_e" valueReference="95" causality="parameter" variability="fixed"
      description="Crankshaft and flywheel inertia J_e: ADVISOR's fc_inertia of its SI engines; docs/dynamic.md">
      <Real unit="kg.m2" start="0.1"/>
    </ScalarVariable>
    <!-- 106 --><ScalarVariable name="gen.J" valueReference="96" causality="parameter" variability="fixed"
      description="Generator rotor inertia J_gen: a 50 kW permanent-magnet rotor (our choice); docs/dynamic.md">
      <Real unit="kg.m2" start="0.05"/>
    </ScalarVariable>
    <!-- 107 --><ScalarVariable name="gen.tau_max" valueReference="97" causality="parameter" variability="fixed"
      description="Generator torque limit tau_gen,max, both directions: twice the 50 kW engine's peak torque (our choice); docs/dynamic.md">
      <Real unit="N.m" start="200.0"/>
    </ScalarVariable>
    <!-- 108 --><ScalarVariable name="mg2.J" valueReference="98" causality="parameter" variability="fixed"
      description="MG2 rotor inertia J_m (our choice); docs/dynamic.md">
      <Real unit="kg.m2" start="0.05"/>
    </ScalarVariable>
    <!-- 109 --><ScalarVariable name="mg2.T" valueReference="99" causality="parameter" variability="fixed"
      description="MG2 torque time constant T_m: current loop and inverter of a vector-controlled machine (our choice); docs/dynamic.md">
      <Real unit="s" start="0.015"/>
    </ScalarVariable>
    <!-- 110 --><ScalarVariable name="mg2.tau_max" valueReference="100" causality="parameter" variability="fixed"
      description="MG2 torque limit tau_m,max, both directions: after the Prius THS II MG2 of 50 kW (our choice); docs/dynamic.md">
      <Real unit="N.m" start="400.0"/>
    </ScalarVariable>
    <!-- 111 --><ScalarVariable name="genset.omega_n" valueReference="101" causality="parameter" variability="fixed"
      description="Bandwidth of the engine-generator set's speed loop omega_n: well below the torque responses (our choice); docs/dynamic.md">
      <Real unit="rad/s" start="10.0"/>
    </ScalarVariable>
    <!-- 112 --><ScalarVariable name="genset.tau_crank" valueReference="102" causality="parameter" variability="fixed"
      description="Generator torque cranking the set on a start tau_crank: cranking in about 0.5 s (our choice); docs/dynamic.md">
      <Real unit="N.m" start="40.0"/>
    </ScalarVariable>
    <!-- 113 --><ScalarVariable name="engine.k_fire" valueReference="103" causality="parameter" variability="fixed"
      description="Crank speed, against idle, at which the engine fires on a start k_fire (our choice); docs/dynamic.md">
      <Real unit="1" start="0.8"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="41" dependencies="37 38 39 40"/>
      <Unknown index="42" dependencies="37 38 39 40"/>
      <Unknown index="43" dependencies="37 38 39 40"/>
      <Unknown index="44" dependencies="37 38 39 40"/>
      <Unknown index="45" dependencies="37 38 39 40"/>
      <Unknown index="46" dependencies="37 38 39 40"/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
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
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies="37 38 39 40"/>
      <Unknown index="83" dependencies="37 38 39 40"/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
