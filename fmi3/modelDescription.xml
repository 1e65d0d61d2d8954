<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
    fmiVersion="3.0"
    modelName="HydraulicTensioner"
    instantiationToken="{6b1f6f5e-3c0e-4d2a-9a57-5e2c7a1d0009}"
    description="Hydraulic automatic tensioner of an engine timing-chain drive (Feng, Yang, Wang): plunger stroke and velocity in, force on the chain guide out"
    version="0.1.0"
    generationTool="hydraulic-tensioner 0.1.0 (src/model_description_fmi3.rs)"
    variableNamingConvention="structured">
  <ModelExchange
      modelIdentifier="HydraulicTensioner"
      needsExecutionTool="false"
      canBeInstantiatedOnlyOncePerProcess="false"
      canGetAndSetFMUState="false"
      canSerializeFMUState="false"
      providesDirectionalDerivatives="false"
      providesAdjointDerivatives="false"
      needsCompletedIntegratorStep="true"
      providesEvaluateDiscreteStates="false"/>
  <CoSimulation
      modelIdentifier="HydraulicTensioner"
      needsExecutionTool="false"
      canBeInstantiatedOnlyOncePerProcess="false"
      canGetAndSetFMUState="true"
      canSerializeFMUState="true"
      providesDirectionalDerivatives="false"
      providesAdjointDerivatives="false"
      canHandleVariableCommunicationStepSize="true"
      maxOutputDerivativeOrder="1"
      providesIntermediateUpdate="false"
      mightReturnEarlyFromDoStep="false"
      canReturnEarlyAfterIntermediateUpdate="false"
      hasEventMode="false"
      providesEvaluateDiscreteStates="false"/>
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
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="plunger.s" valueReference="1" description="Plunger stroke into the housing from the installed position (compression positive), -X_p of Eq. (18)" causality="input" variability="continuous" unit="m" displayUnit="mm" start="0" min="-0.1" max="0.1"/>
    <Float64 name="plunger.v" valueReference="2" description="Plunger velocity d(plunger.s)/dt (compression positive)" causality="input" variability="continuous" unit="m/s" start="0" min="-100" max="100"/>
    <Float64 name="supply.p" valueReference="3" description="Absolute oil supply pressure at the check-valve inlet, P_e of Eqs. (2)-(3); at least 1 kPa (a liquid supply)" causality="input" variability="continuous" unit="Pa" displayUnit="MPa" start="501325" min="1000" max="1e8"/>
    <Float64 name="oil.T" valueReference="4" description="Oil temperature" causality="input" variability="continuous" unit="K" displayUnit="degC" start="373.15" min="223.15" max="473.15"/>
    <Float64 name="plunger.FExt" valueReference="5" description="Force-driven only (plunger.forceDriven): the host&apos;s force on the plunger along plunger.s (pushing it into the housing positive), F of Eq. (1) with gravity F_g; over a communication step it follows plunger.FExt + dFExt/dt tau + plunger.dFExt_ds (s - s_k) + plunger.dFExt_dv (v - v_k), with dFExt/dt from fmi2SetRealInputDerivatives (0 if not set). Ignored while plunger.forceDriven is false" causality="input" variability="continuous" unit="N" start="0" min="-1000000" max="1000000"/>
    <Float64 name="plunger.dFExt_ds" valueReference="6" description="Force-driven only: d plunger.FExt / d plunger.s of the host at the step&apos;s start (its linearisation: minus the stiffness the host puts on the plunger, e.g. -2e5 N/m for a taut chain span of that stiffness), so that the FMU&apos;s implicit step sees the host&apos;s spring; 0 holds plunger.FExt over the step (explicit coupling)" causality="input" variability="continuous" unit="N/m" displayUnit="N/mm" start="0" min="-1e10" max="1e10"/>
    <Float64 name="plunger.dFExt_dv" valueReference="7" description="Force-driven only: d plunger.FExt / d plunger.v of the host at the step&apos;s start (minus the damping the host puts on the plunger)" causality="input" variability="continuous" unit="N.s/m" start="0" min="-1e8" max="1e8"/>
    <Float64 name="plunger.F" valueReference="101" description="Force of the tensioner on the guide along the plunger axis, outward positive: spring plus (P_c - P_a) pi r^2, Eq. (1)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="chamber.p" valueReference="102" description="Absolute pressure in the high-pressure chamber, P_c of Eq. (20)" causality="output" variability="continuous" initial="calculated" unit="Pa" displayUnit="MPa"/>
    <Float64 name="leakage.Q" valueReference="103" description="Leakage flow out of the chamber through the plunger clearance, Eq. (7)" causality="output" variability="continuous" initial="calculated" unit="m3/s" displayUnit="mm3/s"/>
    <Float64 name="checkValve.Q" valueReference="104" description="Flow through the check valve into the chamber (negative: reverse flow before the ball seats), Eq. (3)" causality="output" variability="continuous" initial="calculated" unit="m3/s" displayUnit="mm3/s"/>
    <Float64 name="checkValve.x" valueReference="105" description="Check-ball lift off its seat, X_B of Eq. (2)" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm"/>
    <Float64 name="checkValve.v" valueReference="106" description="Check-ball velocity (opening positive)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="relief.Q" valueReference="107" description="Flow through the relief valve (0 when relief.enabled is false)" causality="output" variability="continuous" initial="calculated" unit="m3/s" displayUnit="mm3/s"/>
    <Float64 name="chamber.V" valueReference="108" description="Oil volume of the high-pressure chamber including the plunger bore&apos;s, V_c of Eq. (18)" causality="output" variability="continuous" initial="calculated" unit="m3" displayUnit="mm3"/>
    <Float64 name="oil.bulkModulus" valueReference="109" description="Effective bulk modulus of the oil-air mixture in the chamber, E_Res of Eq. (9)" causality="output" variability="continuous" initial="calculated" unit="Pa" displayUnit="MPa"/>
    <Float64 name="oil.mu" valueReference="110" description="Dynamic viscosity of the oil at oil.T (ASTM D341 Walther line)" causality="output" variability="continuous" initial="calculated" unit="Pa.s" displayUnit="mPa.s"/>
    <Float64 name="oil.rho" valueReference="111" description="Oil density at oil.T" causality="output" variability="continuous" initial="calculated" unit="kg/m3"/>
    <Float64 name="oil.freeAir" valueReference="112" description="Free-air volume fraction of the chamber&apos;s oil at oil.airReferencePressure: oil.airContent plus released dissolved air" causality="output" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="plunger.dF_ds" valueReference="120" description="Step Jacobian K = d plunger.F(t+h) / d plunger.s(t) of the last communication step from t to t+h, the inputs held as the FMU holds them (stroke plunger.s + plunger.v tau, with the velocity&apos;s derivative if set; supply.p and oil.T held): spring.k plus the chamber pressure&apos;s response, from the integrator&apos;s sensitivities. Before the first step spring.k (a step of zero length); 0 while stepJacobian.enabled is false. Not FMI&apos;s instantaneous directional derivative, whose d plunger.F/d plunger.s is spring.k alone (the pressure is a state)" causality="output" variability="continuous" initial="calculated" unit="N/m" displayUnit="N/mm"/>
    <Float64 name="plunger.dF_dv" valueReference="121" description="Step Jacobian C = d plunger.F(t+h) / d plunger.v(t) of the last communication step from t to t+h, the inputs held as for plunger.dF_ds: spring.k h plus the chamber pressure&apos;s response. Before the first step, and while stepJacobian.enabled is false, 0" causality="output" variability="continuous" initial="calculated" unit="N.s/m" displayUnit="N.s/mm"/>
    <Float64 name="chamber.dp_ds" valueReference="122" description="Step Jacobian d chamber.p(t+h) / d plunger.s(t) of the last communication step from t to t+h, the inputs held as for plunger.dF_ds. Before the first step, and while stepJacobian.enabled is false, 0" causality="output" variability="continuous" initial="calculated" unit="Pa/m" displayUnit="MPa/mm"/>
    <Float64 name="chamber.dp_dv" valueReference="123" description="Step Jacobian d chamber.p(t+h) / d plunger.v(t) of the last communication step from t to t+h, the inputs held as for plunger.dF_ds. Before the first step, and while stepJacobian.enabled is false, 0" causality="output" variability="continuous" initial="calculated" unit="Pa.s/m" displayUnit="MPa.s/mm"/>
    <Float64 name="plunger.FMean" valueReference="124" description="Mean of plunger.F over the last communication step from t to t+h, (1/h) int F dt, the inputs held as the FMU holds them (stroke plunger.s + plunger.v tau, with the velocity&apos;s derivative if set): h plunger.FMean is the impulse the tensioner gave the guide over the step, and with the stroke on that path the work it took is h plunger.FMean plunger.v. Always computed. Before the first step plunger.F at the current time (a step of zero length)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="plunger.dFMean_ds" valueReference="125" description="d plunger.FMean / d plunger.s(t) of the last communication step, the inputs held as for plunger.FMean: spring.k plus the mean pressure&apos;s response, from the integrator&apos;s sensitivities. Before the first step spring.k (a step of zero length); 0 while stepJacobian.enabled is false" causality="output" variability="continuous" initial="calculated" unit="N/m" displayUnit="N/mm"/>
    <Float64 name="plunger.dFMean_dv" valueReference="126" description="d plunger.FMean / d plunger.v(t) of the last communication step, the inputs held as for plunger.FMean: spring.k h/2 plus the mean pressure&apos;s response. Before the first step, and while stepJacobian.enabled is false, 0" causality="output" variability="continuous" initial="calculated" unit="N.s/m" displayUnit="N.s/mm"/>
    <Float64 name="plunger.stroke" valueReference="127" description="Plunger stroke the FMU computes with (compression positive): with plunger.forceDriven its own state, integrated from Eq. (1); otherwise plunger.s (at a step&apos;s end the held motion&apos;s end)" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm"/>
    <Float64 name="plunger.velocity" valueReference="128" description="Plunger velocity the FMU computes with: with plunger.forceDriven its own state; otherwise plunger.v" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="plunger.FMax" valueReference="129" description="Largest plunger.F over the last communication step, at the integrator&apos;s own steps (which resolve the impacts of the plunger on its oil column a host&apos;s step may fall between). Before the first step plunger.F" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="plunger.r" valueReference="1001" description="Outer radius of the plunger: hydraulic area pi r^2 (Eq. (1)) and leakage circumference 2 pi r (Eq. (6))" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.005" min="0" max="0.1"/>
    <Float64 name="chamber.V0" valueReference="1002" description="High-pressure chamber volume at plunger.s = 0, V_c0 of Eq. (18)" causality="parameter" variability="fixed" initial="exact" unit="m3" displayUnit="mm3" start="3.927e-7" min="0" max="0.001"/>
    <Float64 name="spring.k" valueReference="1003" description="Stiffness of the plunger (retainer) spring, K_p of Eq. (1)" causality="parameter" variability="fixed" initial="exact" unit="N/m" displayUnit="N/mm" start="1000" min="0" max="1e7"/>
    <Float64 name="spring.F0" valueReference="1004" description="Plunger spring force at plunger.s = 0 (preload), K_p X_p0 of Eq. (1)" causality="parameter" variability="fixed" initial="exact" unit="N" start="20" min="0" max="10000"/>
    <Float64 name="plunger.rInner" valueReference="1006" description="Inner radius of the hollow plunger: radius of its oil-filled bore (plunger.boreDepth); no hydraulic area" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.004" min="0" max="0.1"/>
    <Float64 name="plunger.boreDepth" valueReference="1007" description="Depth of the hollow plunger&apos;s bore that is open to the chamber and full of oil: adds pi rInner^2 boreDepth to the oil volume of Eqs. (18)-(20) (compliance and entrained air), not to the area" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0" min="0" max="0.5"/>
    <Float64 name="ambient.p" valueReference="1005" description="Absolute pressure outside the tensioner, P_a of Eqs. (1) and (7)" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" start="101325" min="0" max="1000000"/>
    <Float64 name="leakage.h" valueReference="1010" description="Radial clearance between plunger and housing, h of Eq. (6)" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="3.5e-5" min="0" max="0.001"/>
    <Float64 name="leakage.L" valueReference="1011" description="Length of the leakage gap, L of Eq. (6)" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.03" min="0" max="1"/>
    <Float64 name="leakage.eccentricity" valueReference="1012" description="Eccentricity ratio e/h of the plunger in its bore (0 concentric, 1 touching), Eq. (6)" causality="parameter" variability="fixed" initial="exact" unit="1" start="0" min="0" max="1"/>
    <Float64 name="checkValve.rBall" valueReference="1020" description="Check-ball radius, r_s of Eq. (5)" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.002" min="0" max="0.05"/>
    <Float64 name="checkValve.dSeat" valueReference="1021" description="Diameter of the sharp-edged valve seat; sets the cone half-angle of Eq. (5) and the pressure area A_B of Eq. (2)" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.0025" min="0" max="0.1"/>
    <Float64 name="checkValve.xMax" valueReference="1022" description="Maximum ball lift (stop of the ball cage)" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.0005" min="0" max="0.05"/>
    <Float64 name="checkValve.mBall" valueReference="1023" description="Check-ball mass, m_B of Eq. (2)" causality="parameter" variability="fixed" initial="exact" unit="kg" displayUnit="g" start="0.0002" min="0" max="1"/>
    <Float64 name="checkValve.k" valueReference="1024" description="Check-valve spring stiffness, K_s of Eq. (2)" causality="parameter" variability="fixed" initial="exact" unit="N/m" displayUnit="N/mm" start="200" min="0" max="1000000"/>
    <Float64 name="checkValve.F0" valueReference="1025" description="Check-valve spring force with the ball on its seat (preload), F_s of Eq. (2)" causality="parameter" variability="fixed" initial="exact" unit="N" start="0.05" min="0" max="100"/>
    <Float64 name="checkValve.c" valueReference="1026" description="Viscous damping of the ball motion, C_s of Eq. (2)" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" start="0.001" min="0" max="1000"/>
    <Float64 name="checkValve.Cd" valueReference="1027" description="Discharge coefficient of the ball-seat orifice, C_d of Eq. (3)" causality="parameter" variability="fixed" initial="exact" unit="1" start="0.7" min="0" max="1"/>
    <Float64 name="checkValve.dpTransition" valueReference="1028" description="Pressure difference below which the orifice flow of Eq. (3) turns laminar (linear in the pressure difference)" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" start="70000" min="0" max="1000000"/>
    <Float64 name="checkValve.restitution" valueReference="1029" description="Coefficient of restitution of the ball at its seat and stop (0: the oil film absorbs the impact)" causality="parameter" variability="fixed" initial="exact" unit="1" start="0" min="0" max="0.95"/>
    <Boolean name="checkValve.reverseFlow" valueReference="1030" description="Let oil flow back to the supply while the ball is off its seat (true), or block it as Eq. (4) does (false)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="checkValve.roughness" valueReference="1031" description="Oil film left between ball and seat when they touch (combined surface roughness): the smallest gap of the squeeze film" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="um" start="2e-7" min="0" max="0.0001"/>
    <Boolean name="checkValve.squeezeFilm" valueReference="1032" description="Damp the ball by the squeeze film between ball and seat (true), or only by checkValve.c as Eq. (2) does (false)" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="oil.nu40" valueReference="1040" description="Kinematic viscosity of the oil at 40 degC (first point of the ASTM D341 Walther line)" causality="parameter" variability="fixed" initial="exact" unit="m2/s" displayUnit="mm2/s" start="6.2e-5" min="0" max="0.01"/>
    <Float64 name="oil.nu100" valueReference="1041" description="Kinematic viscosity of the oil at 100 degC (second point of the ASTM D341 Walther line)" causality="parameter" variability="fixed" initial="exact" unit="m2/s" displayUnit="mm2/s" start="1.05e-5" min="0" max="0.01"/>
    <Float64 name="oil.rho15" valueReference="1042" description="Oil density at 15 degC" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" start="850" min="0" max="2000"/>
    <Float64 name="oil.thermalExpansion" valueReference="1043" description="Volumetric thermal expansion coefficient of the oil: rho(T) = rho15 / (1 + alpha (T - 288.15 K))" causality="parameter" variability="fixed" initial="exact" unit="1/K" start="0.00074" min="0" max="0.01"/>
    <Float64 name="oil.E0" valueReference="1044" description="Bulk modulus of the air-free oil at oil.airReferencePressure and 100 degC, E_oil0 of Eq. (13)" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" start="1.2e9" min="0" max="1e11"/>
    <Float64 name="oil.EThermalCoefficient" valueReference="1049" description="Temperature coefficient beta of the oil bulk modulus: E_oil0(T) = oil.E0 exp(-beta (T - 373.15 K))" causality="parameter" variability="fixed" initial="exact" unit="1/K" start="0" min="0" max="0.1"/>
    <Float64 name="oil.EPressureCoefficient" valueReference="1045" description="Pressure coefficient of the oil bulk modulus dE_oil/dp, c of Eqs. (13) and (15)" causality="parameter" variability="fixed" initial="exact" unit="1" start="11" min="0" max="100"/>
    <Float64 name="oil.airContent" valueReference="1046" description="Volume fraction of entrained (undissolved) air at oil.airReferencePressure, r_air0 of Eq. (15)" causality="parameter" variability="fixed" initial="exact" unit="1" start="0.001" min="0" max="1"/>
    <Float64 name="oil.airReferencePressure" valueReference="1047" description="Absolute pressure at which oil.airContent is given, P_0 of Eq. (14)" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" start="101325" min="0" max="1e8"/>
    <Float64 name="oil.polytropicExponent" valueReference="1048" description="Polytropic exponent of the air bubbles: 1 isothermal (Eq. (10)), 1.4 isentropic (Eqs. (11)-(12))" causality="parameter" variability="fixed" initial="exact" unit="1" start="1" min="1" max="1.67"/>
    <Float64 name="oil.airSolubility" valueReference="1050" description="Bunsen coefficient of air in the oil (gas volume at 0 degC, 1 atm per oil volume and atm, Henry&apos;s law): dissolved air that comes out below oil.airSaturationPressure" causality="parameter" variability="fixed" initial="exact" unit="1" start="0" min="0" max="1"/>
    <Float64 name="oil.airSaturationPressure" valueReference="1051" description="Absolute pressure at which the supplied oil&apos;s dissolved air is in equilibrium; below it the oil releases air" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" start="101325" min="0" max="1e8"/>
    <Float64 name="oil.airReleaseTime" valueReference="1052" description="Time constant of the release of dissolved air towards equilibrium below oil.airSaturationPressure (used when oil.airSolubility &gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" start="0.1" min="0" max="1000"/>
    <Float64 name="oil.airAbsorptionTime" valueReference="1053" description="Time constant with which released air dissolves again above oil.airSaturationPressure (used when oil.airSolubility &gt; 0)" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" start="1" min="0" max="10000"/>
    <Boolean name="relief.enabled" valueReference="1060" description="Pressure-relief valve from the chamber to ambient present (Section 2.5)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="relief.pCrack" valueReference="1061" description="Absolute chamber pressure at which the relief valve starts to open" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" start="1e7" min="0" max="1e9"/>
    <Float64 name="relief.conductance" valueReference="1062" description="Flow gain of the open relief valve above its cracking pressure" causality="parameter" variability="fixed" initial="exact" unit="m3/(s.Pa)" start="1e-11" min="0" max="1e-6"/>
    <Boolean name="plunger.forceDriven" valueReference="1080" description="Let the FMU move the plunger (true): it integrates Eq. (1) for the stroke with the mass plunger.m under the host&apos;s force plunger.FExt and returns the stroke as plunger.stroke; false: the host prescribes plunger.s and plunger.v and reads the force plunger.F. Structural: set before fmi2ExitInitializationMode" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="plunger.m" valueReference="1081" description="Mass moved with the plunger when plunger.forceDriven is true: m_p of Eq. (1) plus the host&apos;s inertia reduced to the plunger axis (arm, guide shoe) that the FMU should carry" causality="parameter" variability="fixed" initial="exact" unit="kg" displayUnit="g" start="0.01" min="0" max="1000"/>
    <Boolean name="stepJacobian.enabled" valueReference="1070" description="Compute the step-Jacobian outputs (plunger.dF_ds, plunger.dF_dv, chamber.dp_ds, chamber.dp_dv, plunger.dFMean_ds, plunger.dFMean_dv) at each fmi2DoStep; they read 0 while false. Not physics: the FMU&apos;s switch for hosts that couple implicitly (it about doubles a communication step&apos;s cost)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="chamber.logp" valueReference="201" description="Model Exchange state: ln(chamber.p / 1e5 Pa), the chamber pressure on a log scale (it stays positive whatever the host&apos;s integrator tries)" causality="local" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="checkValve.ball.x" valueReference="202" description="Model Exchange state: check-ball lift X_B of Eq. (2) (held at 0 on the seat, at checkValve.xMax on the stop)" causality="local" variability="continuous" initial="calculated" unit="m" reinit="true"/>
    <Float64 name="checkValve.ball.v" valueReference="203" description="Model Exchange state: check-ball velocity dX_B/dt (held at 0 on the seat and on the stop)" causality="local" variability="continuous" initial="calculated" unit="m/s" reinit="true"/>
    <Float64 name="chamber.freeAir" valueReference="204" description="Model Exchange state: free-air volume fraction of the chamber&apos;s oil at oil.airReferencePressure (oil.freeAir)" causality="local" variability="continuous" initial="calculated" unit="1"/>
    <Float64 name="der(chamber.logp)" valueReference="211" description="d chamber.logp / dt = (E_Res / p) dV/dt / V of Eq. (20)" causality="local" variability="continuous" initial="calculated" unit="1/s" derivative="201"/>
    <Float64 name="der(checkValve.ball.x)" valueReference="212" description="d checkValve.ball.x / dt" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="202"/>
    <Float64 name="der(checkValve.ball.v)" valueReference="213" description="d checkValve.ball.v / dt: the ball&apos;s force balance of Eq. (2) over its mass" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="203"/>
    <Float64 name="der(chamber.freeAir)" valueReference="214" description="d chamber.freeAir / dt: release and absorption of dissolved air, and refill with supply oil" causality="local" variability="continuous" initial="calculated" unit="1/s" derivative="204"/>
    <Float64 name="checkValve.seatIndicator" valueReference="221" description="Model Exchange event indicator 0, the seat&apos;s surface: in flight the ball&apos;s lift in m (an impact when it reaches 0), on the seat minus the opening force in N (lift-off when it turns negative), on the stop checkValve.xMax" causality="local" variability="continuous" initial="calculated"/>
    <Float64 name="checkValve.stopIndicator" valueReference="222" description="Model Exchange event indicator 1, the stop&apos;s surface: in flight checkValve.xMax minus the lift in m (an impact at 0), on the stop the force holding the ball there in N (release when negative), on the seat checkValve.xMax" causality="local" variability="continuous" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="101" dependencies="1 201 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- plunger.F -->
    <Output valueReference="102" dependencies="201 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- chamber.p -->
    <Output valueReference="103" dependencies="4 201 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- leakage.Q -->
    <Output valueReference="104" dependencies="3 4 201 202 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- checkValve.Q -->
    <Output valueReference="105" dependencies="202 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- checkValve.x -->
    <Output valueReference="106" dependencies="203 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- checkValve.v -->
    <Output valueReference="107" dependencies="201 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- relief.Q -->
    <Output valueReference="108" dependencies="1 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- chamber.V -->
    <Output valueReference="109" dependencies="201 204 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- oil.bulkModulus -->
    <Output valueReference="110" dependencies="4 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- oil.mu -->
    <Output valueReference="111" dependencies="4 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- oil.rho -->
    <Output valueReference="112" dependencies="204 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- oil.freeAir -->
    <Output valueReference="120" dependencies="1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- plunger.dF_ds -->
    <Output valueReference="121" dependencies="1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- plunger.dF_dv -->
    <Output valueReference="122" dependencies="1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- chamber.dp_ds -->
    <Output valueReference="123" dependencies="1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- chamber.dp_dv -->
    <Output valueReference="124" dependencies="1 201 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- plunger.FMean -->
    <Output valueReference="125" dependencies="1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- plunger.dFMean_ds -->
    <Output valueReference="126" dependencies="1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- plunger.dFMean_dv -->
    <Output valueReference="127" dependencies="1 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- plunger.stroke -->
    <Output valueReference="128" dependencies="2 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- plunger.velocity -->
    <Output valueReference="129" dependencies="1 201 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- plunger.FMax -->
    <ContinuousStateDerivative valueReference="211" dependencies="1 2 3 4 201 202 204 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- der(chamber.logp) -->
    <ContinuousStateDerivative valueReference="212" dependencies="203 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- der(checkValve.ball.x) -->
    <ContinuousStateDerivative valueReference="213" dependencies="3 4 201 202 203 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- der(checkValve.ball.v) -->
    <ContinuousStateDerivative valueReference="214" dependencies="1 3 4 201 202 204 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- der(chamber.freeAir) -->
    <InitialUnknown valueReference="101"/> <!-- plunger.F -->
    <InitialUnknown valueReference="102"/> <!-- chamber.p -->
    <InitialUnknown valueReference="103"/> <!-- leakage.Q -->
    <InitialUnknown valueReference="104"/> <!-- checkValve.Q -->
    <InitialUnknown valueReference="105"/> <!-- checkValve.x -->
    <InitialUnknown valueReference="106"/> <!-- checkValve.v -->
    <InitialUnknown valueReference="107"/> <!-- relief.Q -->
    <InitialUnknown valueReference="108"/> <!-- chamber.V -->
    <InitialUnknown valueReference="109"/> <!-- oil.bulkModulus -->
    <InitialUnknown valueReference="110"/> <!-- oil.mu -->
    <InitialUnknown valueReference="111"/> <!-- oil.rho -->
    <InitialUnknown valueReference="112"/> <!-- oil.freeAir -->
    <InitialUnknown valueReference="120"/> <!-- plunger.dF_ds -->
    <InitialUnknown valueReference="121"/> <!-- plunger.dF_dv -->
    <InitialUnknown valueReference="122"/> <!-- chamber.dp_ds -->
    <InitialUnknown valueReference="123"/> <!-- chamber.dp_dv -->
    <InitialUnknown valueReference="124"/> <!-- plunger.FMean -->
    <InitialUnknown valueReference="125"/> <!-- plunger.dFMean_ds -->
    <InitialUnknown valueReference="126"/> <!-- plunger.dFMean_dv -->
    <InitialUnknown valueReference="127"/> <!-- plunger.stroke -->
    <InitialUnknown valueReference="128"/> <!-- plunger.velocity -->
    <InitialUnknown valueReference="129"/> <!-- plunger.FMax -->
    <InitialUnknown valueReference="201"/> <!-- chamber.logp -->
    <InitialUnknown valueReference="202"/> <!-- checkValve.ball.x -->
    <InitialUnknown valueReference="203"/> <!-- checkValve.ball.v -->
    <InitialUnknown valueReference="204"/> <!-- chamber.freeAir -->
    <InitialUnknown valueReference="211"/> <!-- der(chamber.logp) -->
    <InitialUnknown valueReference="212"/> <!-- der(checkValve.ball.x) -->
    <InitialUnknown valueReference="213"/> <!-- der(checkValve.ball.v) -->
    <InitialUnknown valueReference="214"/> <!-- der(chamber.freeAir) -->
    <EventIndicator valueReference="221" dependencies="3 201 202 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- checkValve.seatIndicator -->
    <EventIndicator valueReference="222" dependencies="3 201 202 1001 1002 1003 1004 1005 1006 1007 1010 1011 1012 1020 1021 1022 1023 1024 1025 1026 1027 1028 1029 1030 1031 1032 1040 1041 1042 1043 1044 1045 1046 1047 1048 1049 1050 1051 1052 1053 1060 1061 1062 1070 1080 1081"/> <!-- checkValve.stopIndicator -->
  </ModelStructure>
</fmiModelDescription>
