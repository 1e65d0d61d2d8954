<?xml version="1.0" encoding="UTF-8"?>
<fmiTerminalsAndIcons fmiVersion="3.0">
  <Terminals>
    <Terminal name="plunger" matchingRule="plug" terminalKind="_HydraulicTensioner_TranslationalFlange_MotionIn" description="The plunger&apos;s translational flange, motion-driven (plunger.forceDriven = false): stroke s and velocity v (compression positive) in, the guide&apos;s force f on the plunger along s out">
      <TerminalMemberVariable variableName="plunger.s" memberName="s" variableKind="signal"/>
      <TerminalMemberVariable variableName="plunger.v" memberName="v" variableKind="signal"/>
      <TerminalMemberVariable variableName="plunger.F" memberName="f" variableKind="inflow"/>
    </Terminal>
    <Terminal name="plungerForceDriven" matchingRule="plug" terminalKind="_HydraulicTensioner_TranslationalFlange_ForceIn" description="The plunger&apos;s translational flange, force-driven (plunger.forceDriven = true): the host&apos;s force f on the plunger along s in, the stroke s and velocity v the FMU integrates out">
      <TerminalMemberVariable variableName="plunger.stroke" memberName="s" variableKind="signal"/>
      <TerminalMemberVariable variableName="plunger.velocity" memberName="v" variableKind="signal"/>
      <TerminalMemberVariable variableName="plunger.FExt" memberName="f" variableKind="inflow"/>
    </Terminal>
  </Terminals>
</fmiTerminalsAndIcons>
