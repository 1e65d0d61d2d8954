<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
    fmiVersion="2.0"
    modelName="HydraulicTensioner"
    guid="{6b1f6f5e-3c0e-4d2a-9a57-5e2c7a1d0009}"
    description="Hydraulic automatic tensioner of an engine timing-chain drive (Feng, Yang, Wang): plunger stroke and velocity in, force on the chain guide out"
    version="0.1.0"
    generationTool="hydraulic-tensioner 0.1.0 (src/model_description.rs)"
    variableNamingConvention="structured"
    numberOfEventIndicators="2">
  <ModelExchange
      modelIdentifier="HydraulicTensioner"
      needsExecutionTool="false"
      completedIntegratorStepNotNeeded="false"
      canBeInstantiatedOnlyOncePerProcess="false"
      canNotUseMemoryManagementFunctions="true"
      canGetAndSetFMUstate="false"
      canSerializeFMUstate="false"
      providesDirectionalDerivative="false"/>
  <CoSimulation
      modelIdentifier="HydraulicTensioner"
      needsExecutionTool="false"
      canHandleVariableCommunicationStepSize="true"
      canInterpolateInputs="true"
      maxOutputDerivativeOrder="0"
      canRunAsynchronuously="false"
      canBeInstantiatedOnlyOncePerProcess="false"
      canNotUseMemoryManagementFunctions="true"
      canGetAndSetFMUstate="true"
      canSerializeFMUstate="true"
      providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
      <DisplayUnit name="um" factor="1000000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="MPa" factor="1e-6"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
      <DisplayUnit name="degC" factor="1" offset="-273.15"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="mm3/s" factor="1e9"/>
      <DisplayUnit name="L/min" factor="60000"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="mm3" factor="1e9"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="g" factor="1000"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="N/mm" factor="0.001"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
      <DisplayUnit name="N.s/mm" factor="0.001"/>
    </Unit>
    <Unit name="Pa/m">
      <BaseUnit kg="1" m="-2" s="-2"/>
      <DisplayUnit name="MPa/mm" factor="1e-9"/>
    </Unit>
    <Unit name="Pa.s/m">
      <BaseUnit kg="1" m="-2" s="-1"/>
      <DisplayUnit name="MPa.s/mm" factor="1e-9"/>
    </Unit>
    <Unit name="m2/s">
      <BaseUnit m="2" s="-1"/>
      <DisplayUnit name="mm2/s" factor="1000000"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="Pa.s">
      <BaseUnit kg="1" m="-1" s="-1"/>
      <DisplayUnit name="mPa.s" factor="1000"/>
    </Unit>
    <Unit name="1/K">
      <BaseUnit K="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="m3/(s.Pa)">
      <BaseUnit kg="-1" m="4" s="1"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Mode changes, FMU state operations and check-ball seat/stop events"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning, with the reason"/>
    <Category name="logStatusError" description="Calls that return fmi2Error: illegal call sequences, bad arguments, failed steps"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal: the instance cannot be used any more"/>
    <Category name="logAll" description="Every message of the other categories"/>
  </LogCategories>
  <DefaultExperiment
      startTime="0"
      stopTime="0.1"
      tolerance="0.0001"
      stepSize="1e-5"/>
  <ModelVariables>
    <ScalarVariable name="plunger.s" valueReference="1" description="Plunger stroke into the housing from the installed position (compression positive), -X_p of Eq. (18)" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0" min="-0.1" max="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.v" valueReference="2" description="Plunger velocity d(plunger.s)/dt (compression positive)" causality="input" variability="continuous">
      <Real unit="m/s" start="0" min="-100" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="supply.p" valueReference="3" description="Absolute oil supply pressure at the check-valve inlet, P_e of Eqs. (2)-(3); at least 1 kPa (a liquid supply)" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="MPa" start="501325" min="1000" max="1e8"/>
    </ScalarVariable>
    <ScalarVariable name="oil.T" valueReference="4" description="Oil temperature" causality="input" variability="continuous">
      <Real unit="K" displayUnit="degC" start="373.15" min="223.15" max="473.15"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.FExt" valueReference="5" description="Force-driven only (plunger.forceDriven): the host&apos;s force on the plunger along plunger.s (pushing it into the housing positive), F of Eq. (1) with gravity F_g; over a communication step it follows plunger.FExt + dFExt/dt tau + plunger.dFExt_ds (s - s_k) + plunger.dFExt_dv (v - v_k), with dFExt/dt from fmi2SetRealInputDerivatives (0 if not set). Ignored while plunger.forceDriven is false" causality="input" variability="continuous">
      <Real unit="N" start="0" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.dFExt_ds" valueReference="6" description="Force-driven only: d plunger.FExt / d plunger.s of the host at the step&apos;s start (its linearisation: minus the stiffness the host puts on the plunger, e.g. -2e5 N/m for a taut chain span of that stiffness), so that the FMU&apos;s implicit step sees the host&apos;s spring; 0 holds plunger.FExt over the step (explicit coupling)" causality="input" variability="continuous">
      <Real unit="N/m" displayUnit="N/mm" start="0" min="-1e10" max="1e10"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.dFExt_dv" valueReference="7" description="Force-driven only: d plunger.FExt / d plunger.v of the host at the step&apos;s start (minus the damping the host puts on the plunger)" causality="input" variability="continuous">
      <Real unit="N.s/m" start="0" min="-1e8" max="1e8"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.F" valueReference="101" description="Force of the tensioner on the guide along the plunger axis, outward positive: spring plus (P_c - P_a) pi r^2, Eq. (1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="chamber.p" valueReference="102" description="Absolute pressure in the high-pressure chamber, P_c of Eq. (20)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="MPa"/>
    </ScalarVariable>
    <ScalarVariable name="leakage.Q" valueReference="103" description="Leakage flow out of the chamber through the plunger clearance, Eq. (7)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="mm3/s"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.Q" valueReference="104" description="Flow through the check valve into the chamber (negative: reverse flow before the ball seats), Eq. (3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="mm3/s"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.x" valueReference="105" description="Check-ball lift off its seat, X_B of Eq. (2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.v" valueReference="106" description="Check-ball velocity (opening positive)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="relief.Q" valueReference="107" description="Flow through the relief valve (0 when relief.enabled is false)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="mm3/s"/>
    </ScalarVariable>
    <ScalarVariable name="chamber.V" valueReference="108" description="Oil volume of the high-pressure chamber including the plunger bore&apos;s, V_c of Eq. (18)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3" displayUnit="mm3"/>
    </ScalarVariable>
    <ScalarVariable name="oil.bulkModulus" valueReference="109" description="Effective bulk modulus of the oil-air mixture in the chamber, E_Res of Eq. (9)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="MPa"/>
    </ScalarVariable>
    <ScalarVariable name="oil.mu" valueReference="110" description="Dynamic viscosity of the oil at oil.T (ASTM D341 Walther line)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa.s" displayUnit="mPa.s"/>
    </ScalarVariable>
    <ScalarVariable name="oil.rho" valueReference="111" description="Oil density at oil.T" causality="output" variability="continuous" initial="calculated">
      <Real unit="kg/m3"/>
    </ScalarVariable>
    <ScalarVariable name="oil.freeAir" valueReference="112" description="Free-air volume fraction of the chamber&apos;s oil at oil.airReferencePressure: oil.airContent plus released dissolved air" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.dF_ds" valueReference="120" description="Step Jacobian K = d plunger.F(t+h) / d plunger.s(t) of the last communication step from t to t+h, the inputs held as the FMU holds them (stroke plunger.s + plunger.v tau, with the velocity&apos;s derivative if set; supply.p and oil.T held): spring.k plus the chamber pressure&apos;s response, from the integrator&apos;s sensitivities. Before the first step spring.k (a step of zero length); 0 while stepJacobian.enabled is false. Not FMI&apos;s instantaneous directional derivative, whose d plunger.F/d plunger.s is spring.k alone (the pressure is a state)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m" displayUnit="N/mm"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.dF_dv" valueReference="121" description="Step Jacobian C = d plunger.F(t+h) / d plunger.v(t) of the last communication step from t to t+h, the inputs held as for plunger.dF_ds: spring.k h plus the chamber pressure&apos;s response. Before the first step, and while stepJacobian.enabled is false, 0" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.s/m" displayUnit="N.s/mm"/>
    </ScalarVariable>
    <ScalarVariable name="chamber.dp_ds" valueReference="122" description="Step Jacobian d chamber.p(t+h) / d plunger.s(t) of the last communication step from t to t+h, the inputs held as for plunger.dF_ds. Before the first step, and while stepJacobian.enabled is false, 0" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa/m" displayUnit="MPa/mm"/>
    </ScalarVariable>
    <ScalarVariable name="chamber.dp_dv" valueReference="123" description="Step Jacobian d chamber.p(t+h) / d plunger.v(t) of the last communication step from t to t+h, the inputs held as for plunger.dF_ds. Before the first step, and while stepJacobian.enabled is false, 0" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa.s/m" displayUnit="MPa.s/mm"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.FMean" valueReference="124" description="Mean of plunger.F over the last communication step from t to t+h, (1/h) int F dt, the inputs held as the FMU holds them (stroke plunger.s + plunger.v tau, with the velocity&apos;s derivative if set): h plunger.FMean is the impulse the tensioner gave the guide over the step, and with the stroke on that path the work it took is h plunger.FMean plunger.v. Always computed. Before the first step plunger.F at the current time (a step of zero length)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.dFMean_ds" valueReference="125" description="d plunger.FMean / d plunger.s(t) of the last communication step, the inputs held as for plunger.FMean: spring.k plus the mean pressure&apos;s response, from the integrator&apos;s sensitivities. Before the first step spring.k (a step of zero length); 0 while stepJacobian.enabled is false" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m" displayUnit="N/mm"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.dFMean_dv" valueReference="126" description="d plunger.FMean / d plunger.v(t) of the last communication step, the inputs held as for plunger.FMean: spring.k h/2 plus the mean pressure&apos;s response. Before the first step, and while stepJacobian.enabled is false, 0" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.s/m" displayUnit="N.s/mm"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.stroke" valueReference="127" description="Plunger stroke the FMU computes with (compression positive): with plunger.forceDriven its own state, integrated from Eq. (1); otherwise plunger.s (at a step&apos;s end the held motion&apos;s end)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.velocity" valueReference="128" description="Plunger velocity the FMU computes with: with plunger.forceDriven its own state; otherwise plunger.v" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.FMax" valueReference="129" description="Largest plunger.F over the last communication step, at the integrator&apos;s own steps (which resolve the impacts of the plunger on its oil column a host&apos;s step may fall between). Before the first step plunger.F" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.r" valueReference="1001" description="Outer radius of the plunger: hydraulic area pi r^2 (Eq. (1)) and leakage circumference 2 pi r (Eq. (6))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.005" min="0" max="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="chamber.V0" valueReference="1002" description="High-pressure chamber volume at plunger.s = 0, V_c0 of Eq. (18)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" displayUnit="mm3" start="3.927e-7" min="0" max="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="spring.k" valueReference="1003" description="Stiffness of the plunger (retainer) spring, K_p of Eq. (1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" displayUnit="N/mm" start="1000" min="0" max="1e7"/>
    </ScalarVariable>
    <ScalarVariable name="spring.F0" valueReference="1004" description="Plunger spring force at plunger.s = 0 (preload), K_p X_p0 of Eq. (1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="20" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.rInner" valueReference="1006" description="Inner radius of the hollow plunger: radius of its oil-filled bore (plunger.boreDepth); no hydraulic area" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.004" min="0" max="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.boreDepth" valueReference="1007" description="Depth of the hollow plunger&apos;s bore that is open to the chamber and full of oil: adds pi rInner^2 boreDepth to the oil volume of Eqs. (18)-(20) (compliance and entrained air), not to the area" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0" min="0" max="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="ambient.p" valueReference="1005" description="Absolute pressure outside the tensioner, P_a of Eqs. (1) and (7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" start="101325" min="0" max="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="leakage.h" valueReference="1010" description="Radial clearance between plunger and housing, h of Eq. (6)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="3.5e-5" min="0" max="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="leakage.L" valueReference="1011" description="Length of the leakage gap, L of Eq. (6)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.03" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="leakage.eccentricity" valueReference="1012" description="Eccentricity ratio e/h of the plunger in its bore (0 concentric, 1 touching), Eq. (6)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.rBall" valueReference="1020" description="Check-ball radius, r_s of Eq. (5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.002" min="0" max="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.dSeat" valueReference="1021" description="Diameter of the sharp-edged valve seat; sets the cone half-angle of Eq. (5) and the pressure area A_B of Eq. (2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0025" min="0" max="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.xMax" valueReference="1022" description="Maximum ball lift (stop of the ball cage)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.0005" min="0" max="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.mBall" valueReference="1023" description="Check-ball mass, m_B of Eq. (2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" displayUnit="g" start="0.0002" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.k" valueReference="1024" description="Check-valve spring stiffness, K_s of Eq. (2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" displayUnit="N/mm" start="200" min="0" max="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.F0" valueReference="1025" description="Check-valve spring force with the ball on its seat (preload), F_s of Eq. (2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.05" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.c" valueReference="1026" description="Viscous damping of the ball motion, C_s of Eq. (2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" start="0.001" min="0" max="1000"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.Cd" valueReference="1027" description="Discharge coefficient of the ball-seat orifice, C_d of Eq. (3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.7" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.dpTransition" valueReference="1028" description="Pressure difference below which the orifice flow of Eq. (3) turns laminar (linear in the pressure difference)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" start="70000" min="0" max="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.restitution" valueReference="1029" description="Coefficient of restitution of the ball at its seat and stop (0: the oil film absorbs the impact)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0" min="0" max="0.95"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.reverseFlow" valueReference="1030" description="Let oil flow back to the supply while the ball is off its seat (true), or block it as Eq. (4) does (false)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.roughness" valueReference="1031" description="Oil film left between ball and seat when they touch (combined surface roughness): the smallest gap of the squeeze film" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="2e-7" min="0" max="0.0001"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.squeezeFilm" valueReference="1032" description="Damp the ball by the squeeze film between ball and seat (true), or only by checkValve.c as Eq. (2) does (false)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="oil.nu40" valueReference="1040" description="Kinematic viscosity of the oil at 40 degC (first point of the ASTM D341 Walther line)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2/s" displayUnit="mm2/s" start="6.2e-5" min="0" max="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="oil.nu100" valueReference="1041" description="Kinematic viscosity of the oil at 100 degC (second point of the ASTM D341 Walther line)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2/s" displayUnit="mm2/s" start="1.05e-5" min="0" max="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="oil.rho15" valueReference="1042" description="Oil density at 15 degC" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" start="850" min="0" max="2000"/>
    </ScalarVariable>
    <ScalarVariable name="oil.thermalExpansion" valueReference="1043" description="Volumetric thermal expansion coefficient of the oil: rho(T) = rho15 / (1 + alpha (T - 288.15 K))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/K" start="0.00074" min="0" max="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="oil.E0" valueReference="1044" description="Bulk modulus of the air-free oil at oil.airReferencePressure and 100 degC, E_oil0 of Eq. (13)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" start="1.2e9" min="0" max="1e11"/>
    </ScalarVariable>
    <ScalarVariable name="oil.EThermalCoefficient" valueReference="1049" description="Temperature coefficient beta of the oil bulk modulus: E_oil0(T) = oil.E0 exp(-beta (T - 373.15 K))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/K" start="0" min="0" max="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="oil.EPressureCoefficient" valueReference="1045" description="Pressure coefficient of the oil bulk modulus dE_oil/dp, c of Eqs. (13) and (15)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="11" min="0" max="100"/>
    </ScalarVariable>
    <ScalarVariable name="oil.airContent" valueReference="1046" description="Volume fraction of entrained (undissolved) air at oil.airReferencePressure, r_air0 of Eq. (15)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.001" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="oil.airReferencePressure" valueReference="1047" description="Absolute pressure at which oil.airContent is given, P_0 of Eq. (14)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" start="101325" min="0" max="1e8"/>
    </ScalarVariable>
    <ScalarVariable name="oil.polytropicExponent" valueReference="1048" description="Polytropic exponent of the air bubbles: 1 isothermal (Eq. (10)), 1.4 isentropic (Eqs. (11)-(12))" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="1" min="1" max="1.67"/>
    </ScalarVariable>
    <ScalarVariable name="oil.airSolubility" valueReference="1050" description="Bunsen coefficient of air in the oil (gas volume at 0 degC, 1 atm per oil volume and atm, Henry&apos;s law): dissolved air that comes out below oil.airSaturationPressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0" min="0" max="1"/>
    </ScalarVariable>
    <ScalarVariable name="oil.airSaturationPressure" valueReference="1051" description="Absolute pressure at which the supplied oil&apos;s dissolved air is in equilibrium; below it the oil releases air" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" start="101325" min="0" max="1e8"/>
    </ScalarVariable>
    <ScalarVariable name="oil.airReleaseTime" valueReference="1052" description="Time constant of the release of dissolved air towards equilibrium below oil.airSaturationPressure (used when oil.airSolubility &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" start="0.1" min="0" max="1000"/>
    </ScalarVariable>
    <ScalarVariable name="oil.airAbsorptionTime" valueReference="1053" description="Time constant with which released air dissolves again above oil.airSaturationPressure (used when oil.airSolubility &gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" start="1" min="0" max="10000"/>
    </ScalarVariable>
    <ScalarVariable name="relief.enabled" valueReference="1060" description="Pressure-relief valve from the chamber to ambient present (Section 2.5)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="relief.pCrack" valueReference="1061" description="Absolute chamber pressure at which the relief valve starts to open" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="MPa" start="1e7" min="0" max="1e9"/>
    </ScalarVariable>
    <ScalarVariable name="relief.conductance" valueReference="1062" description="Flow gain of the open relief valve above its cracking pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3/(s.Pa)" start="1e-11" min="0" max="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.forceDriven" valueReference="1080" description="Let the FMU move the plunger (true): it integrates Eq. (1) for the stroke with the mass plunger.m under the host&apos;s force plunger.FExt and returns the stroke as plunger.stroke; false: the host prescribes plunger.s and plunger.v and reads the force plunger.F. Structural: set before fmi2ExitInitializationMode" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="plunger.m" valueReference="1081" description="Mass moved with the plunger when plunger.forceDriven is true: m_p of Eq. (1) plus the host&apos;s inertia reduced to the plunger axis (arm, guide shoe) that the FMU should carry" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" displayUnit="g" start="0.01" min="0" max="1000"/>
    </ScalarVariable>
    <ScalarVariable name="stepJacobian.enabled" valueReference="1070" description="Compute the step-Jacobian outputs (plunger.dF_ds, plunger.dF_dv, chamber.dp_ds, chamber.dp_dv, plunger.dFMean_ds, plunger.dFMean_dv) at each fmi2DoStep; they read 0 while false. Not physics: the FMU&apos;s switch for hosts that couple implicitly (it about doubles a communication step&apos;s cost)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="chamber.logp" valueReference="201" description="Model Exchange state: ln(chamber.p / 1e5 Pa), the chamber pressure on a log scale (it stays positive whatever the host&apos;s integrator tries)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.ball.x" valueReference="202" description="Model Exchange state: check-ball lift X_B of Eq. (2) (held at 0 on the seat, at checkValve.xMax on the stop)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.ball.v" valueReference="203" description="Model Exchange state: check-ball velocity dX_B/dt (held at 0 on the seat and on the stop)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="chamber.freeAir" valueReference="204" description="Model Exchange state: free-air volume fraction of the chamber&apos;s oil at oil.airReferencePressure (oil.freeAir)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="der(chamber.logp)" valueReference="211" description="d chamber.logp / dt = (E_Res / p) dV/dt / V of Eq. (20)" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="73"/>
    </ScalarVariable>
    <ScalarVariable name="der(checkValve.ball.x)" valueReference="212" description="d checkValve.ball.x / dt" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="74"/>
    </ScalarVariable>
    <ScalarVariable name="der(checkValve.ball.v)" valueReference="213" description="d checkValve.ball.v / dt: the ball&apos;s force balance of Eq. (2) over its mass" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="75"/>
    </ScalarVariable>
    <ScalarVariable name="der(chamber.freeAir)" valueReference="214" description="d chamber.freeAir / dt: release and absorption of dissolved air, and refill with supply oil" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="76"/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.seatIndicator" valueReference="221" description="Model Exchange event indicator 0, the seat&apos;s surface: in flight the ball&apos;s lift in m (an impact when it reaches 0), on the seat minus the opening force in N (lift-off when it turns negative), on the stop checkValve.xMax" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="checkValve.stopIndicator" valueReference="222" description="Model Exchange event indicator 1, the stop&apos;s surface: in flight checkValve.xMax minus the lift in m (an impact at 0), on the stop the force holding the ball there in N (release when negative), on the seat checkValve.xMax" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies="1 73"/> <!-- plunger.F -->
      <Unknown index="9" dependencies="73"/> <!-- chamber.p -->
      <Unknown index="10" dependencies="4 73"/> <!-- leakage.Q -->
      <Unknown index="11" dependencies="3 4 73 74"/> <!-- checkValve.Q -->
      <Unknown index="12" dependencies="74"/> <!-- checkValve.x -->
      <Unknown index="13" dependencies="75"/> <!-- checkValve.v -->
      <Unknown index="14" dependencies="73"/> <!-- relief.Q -->
      <Unknown index="15" dependencies="1"/> <!-- chamber.V -->
      <Unknown index="16" dependencies="73 76"/> <!-- oil.bulkModulus -->
      <Unknown index="17" dependencies="4"/> <!-- oil.mu -->
      <Unknown index="18" dependencies="4"/> <!-- oil.rho -->
      <Unknown index="19" dependencies="76"/> <!-- oil.freeAir -->
      <Unknown index="20" dependencies=""/> <!-- plunger.dF_ds -->
      <Unknown index="21" dependencies=""/> <!-- plunger.dF_dv -->
      <Unknown index="22" dependencies=""/> <!-- chamber.dp_ds -->
      <Unknown index="23" dependencies=""/> <!-- chamber.dp_dv -->
      <Unknown index="24" dependencies="1 73"/> <!-- plunger.FMean -->
      <Unknown index="25" dependencies=""/> <!-- plunger.dFMean_ds -->
      <Unknown index="26" dependencies=""/> <!-- plunger.dFMean_dv -->
      <Unknown index="27" dependencies="1"/> <!-- plunger.stroke -->
      <Unknown index="28" dependencies="2"/> <!-- plunger.velocity -->
      <Unknown index="29" dependencies="1 73"/> <!-- plunger.FMax -->
    </Outputs>
    <Derivatives>
      <Unknown index="77" dependencies="1 2 3 4 73 74 76"/> <!-- der(chamber.logp) -->
      <Unknown index="78" dependencies="75"/> <!-- der(checkValve.ball.x) -->
      <Unknown index="79" dependencies="3 4 73 74 75"/> <!-- der(checkValve.ball.v) -->
      <Unknown index="80" dependencies="1 3 4 73 74 76"/> <!-- der(chamber.freeAir) -->
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="8"/> <!-- plunger.F -->
      <Unknown index="9"/> <!-- chamber.p -->
      <Unknown index="10"/> <!-- leakage.Q -->
      <Unknown index="11"/> <!-- checkValve.Q -->
      <Unknown index="12"/> <!-- checkValve.x -->
      <Unknown index="13"/> <!-- checkValve.v -->
      <Unknown index="14"/> <!-- relief.Q -->
      <Unknown index="15"/> <!-- chamber.V -->
      <Unknown index="16"/> <!-- oil.bulkModulus -->
      <Unknown index="17"/> <!-- oil.mu -->
      <Unknown index="18"/> <!-- oil.rho -->
      <Unknown index="19"/> <!-- oil.freeAir -->
      <Unknown index="20"/> <!-- plunger.dF_ds -->
      <Unknown index="21"/> <!-- plunger.dF_dv -->
      <Unknown index="22"/> <!-- chamber.dp_ds -->
      <Unknown index="23"/> <!-- chamber.dp_dv -->
      <Unknown index="24"/> <!-- plunger.FMean -->
      <Unknown index="25"/> <!-- plunger.dFMean_ds -->
      <Unknown index="26"/> <!-- plunger.dFMean_dv -->
      <Unknown index="27"/> <!-- plunger.stroke -->
      <Unknown index="28"/> <!-- plunger.velocity -->
      <Unknown index="29"/> <!-- plunger.FMax -->
      <Unknown index="73"/> <!-- chamber.logp -->
      <Unknown index="74"/> <!-- checkValve.ball.x -->
      <Unknown index="75"/> <!-- checkValve.ball.v -->
      <Unknown index="76"/> <!-- chamber.freeAir -->
      <Unknown index="77"/> <!-- der(chamber.logp) -->
      <Unknown index="78"/> <!-- der(checkValve.ball.x) -->
      <Unknown index="79"/> <!-- der(checkValve.ball.v) -->
      <Unknown index="80"/> <!-- der(chamber.freeAir) -->
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
