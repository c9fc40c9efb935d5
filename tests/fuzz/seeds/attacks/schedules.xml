<?xml version="1.0" encoding="UTF-8"?>
<attacks spacingMin="0.5" spacingMax="250" relativeSpeedMin="-20" relativeSpeedMax="20">
    <attack id="p" type="additive" spacing="-0.2*s" vehicles="v2" begin="50" end="80" period="4" duty="0.5"/>
    <attack id="r" type="multiplicative" relativeSpeed="1 - 0.1*sin(dv)" share="0.5" seed="3" meanOn="2" meanOff="5"/>
    <attack id="t" type="additive" spacing="r1*s" vType="acc" triggerEdge="e1" triggerSpacingBelow="30" duration="10"/>
    <attack id="c" type="additive" relativeSpeed="r2*dv" count="2" begin="0" end="100" triggerSpeedBelow="15" duration="3"/>
</attacks>
