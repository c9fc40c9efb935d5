<?xml version="1.0" encoding="UTF-8"?>
<attacks>
    <attack id="s" message="eventualStop" vehicles="p1" begin="40" end="100"/>
    <attack id="c" message="constSpeedOffset" messageValue="-3" vehicles="p2" begin="0" end="100" period="4" duty="0.5"/>
    <attack id="r" message="randomSpeed" messageRange="30" share="0.5" seed="3" meanOn="2" meanOff="5"/>
    <attack id="p" message="randomPosOffset" messageRange="10,2.5" messageFrom="predecessor" count="2" triggerSpeedBelow="15" duration="3"/>
    <attack id="q" message="constPos" messageValue="100,-1.6" vehicles="p3" begin="10" end="20"/>
    <attack id="g" type="additive" leaderSpeed="2" message="ghost" ghostGap="-10" ghostDecel="4" ghostMode="replace" vehicles="p4" begin="40" end="100"/>
</attacks>
