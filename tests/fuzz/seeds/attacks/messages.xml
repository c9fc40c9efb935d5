<?xml version="1.0" encoding="UTF-8"?>
<attacks>
    <attack id="d" message="delay" messageDelay="0.5" messageDelayRate="0.1" vehicles="p1" begin="40" end="100"/>
    <attack id="j" message="jam" messageLoss="0.5" messageFrom="platoonLeader" share="0.5" seed="3" meanOn="2" meanOff="5"/>
    <attack id="f" message="freeze" vehicles="p2" begin="0" end="100" period="4" duty="0.5"/>
    <attack id="r" type="additive" leaderSpeed="2" message="replay" messageDelay="2" count="2" triggerSpeedBelow="15" duration="3"/>
</attacks>
