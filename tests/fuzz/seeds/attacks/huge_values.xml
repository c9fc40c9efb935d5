<attacks spacingMin="-1" relativeSpeedMax="1e308">
<attack id="a" type="additive" spacing="s=5" relativeSpeed="1,2" vehicles="v2" begin="-1" end="1e308" period="1e308"/>
<attack id="b" type="additive" spacing="-s" count="1000000000000" meanOn="1e308" meanOff="1e-320"/>
<attack id="c" type="additive" spacing="-s" vType="t" triggerSpacingBelow="1e308" triggerSpeedBelow="-1" duration="1e308"/>
</attacks>
