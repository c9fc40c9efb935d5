<?xml version="1.0" encoding="UTF-8"?>
<!-- The sinusoidal-leader platoon of 8 (docs/platoon.md) for Consensus: p0 leads, p1-p7 depart at
     Consensus's equilibrium spacing at 100 km/h, d + h v = 15 + 0.8 x 27.7778 = 37.222 m bumper to bumper.
     maxSpeed 36 m/s (the leader reaches 30.56 m/s), accel 5, decel and emergencyDecel 9 m/s^2
     as in Plexe's and tests/model/plexe_laws_test.cpp's vType. SUMO only moves them. -->
<routes>
    <vType id="platoon" carFollowModel="Krauss" sigma="0" length="5" minGap="2.5" maxSpeed="36"
           accel="5" decel="9" emergencyDecel="9" tau="0.6" speedFactor="1" speedDev="0"
           collisionMinGapFactor="0"/>
    <route id="road" edges="road"/>
    <vehicle id="p0" type="platoon" route="road" depart="0" departPos="2000.000" departSpeed="27.7778" departLane="0"/>
    <vehicle id="p1" type="platoon" route="road" depart="0" departPos="1957.778" departSpeed="27.7778" departLane="0"/>
    <vehicle id="p2" type="platoon" route="road" depart="0" departPos="1915.556" departSpeed="27.7778" departLane="0"/>
    <vehicle id="p3" type="platoon" route="road" depart="0" departPos="1873.333" departSpeed="27.7778" departLane="0"/>
    <vehicle id="p4" type="platoon" route="road" depart="0" departPos="1831.111" departSpeed="27.7778" departLane="0"/>
    <vehicle id="p5" type="platoon" route="road" depart="0" departPos="1788.889" departSpeed="27.7778" departLane="0"/>
    <vehicle id="p6" type="platoon" route="road" depart="0" departPos="1746.667" departSpeed="27.7778" departLane="0"/>
    <vehicle id="p7" type="platoon" route="road" depart="0" departPos="1704.444" departSpeed="27.7778" departLane="0"/>
</routes>
