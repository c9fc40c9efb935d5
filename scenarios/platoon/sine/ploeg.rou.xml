<?xml version="1.0" encoding="UTF-8"?>
<!-- The sinusoidal-leader platoon of 8 (docs/platoon.md) for Ploeg: p0 leads, p1-p7 depart at
     Ploeg's equilibrium spacing at 100 km/h, minGap 2.5 + 2 + 0.5 v (Ploeg h 0.5 s) = 18.389 m bumper to bumper.
     maxSpeed 36 m/s (the leader reaches 30.56 m/s), accel 5, decel and emergencyDecel 9 m/s^2
     as in Plexe's and tests/model/plexe_laws_test.cpp's vType. SUMO only moves them. -->
<routes>
    <vType id="platoon" carFollowModel="Krauss" sigma="0" length="5" minGap="2.5" maxSpeed="36"
           accel="5" decel="9" emergencyDecel="9" tau="0.6" speedFactor="1" speedDev="0"
           collisionMinGapFactor="0"/>
    <route id="road" edges="road"/>
    <vehicle id="p0" type="platoon" route="road" depart="0" departPos="2000.000" departSpeed="27.7778" departLane="0"/>
    <vehicle id="p1" type="platoon" route="road" depart="0" departPos="1976.611" departSpeed="27.7778" departLane="0"/>
    <vehicle id="p2" type="platoon" route="road" depart="0" departPos="1953.222" departSpeed="27.7778" departLane="0"/>
    <vehicle id="p3" type="platoon" route="road" depart="0" departPos="1929.833" departSpeed="27.7778" departLane="0"/>
    <vehicle id="p4" type="platoon" route="road" depart="0" departPos="1906.444" departSpeed="27.7778" departLane="0"/>
    <vehicle id="p5" type="platoon" route="road" depart="0" departPos="1883.056" departSpeed="27.7778" departLane="0"/>
    <vehicle id="p6" type="platoon" route="road" depart="0" departPos="1859.667" departSpeed="27.7778" departLane="0"/>
    <vehicle id="p7" type="platoon" route="road" depart="0" departPos="1836.278" departSpeed="27.7778" departLane="0"/>
</routes>
