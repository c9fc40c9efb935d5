<?xml version="1.0" encoding="UTF-8"?>
<!-- A platoon of 8 (Plexe's tutorial size) on the paper's straight road: p0 leads, p1-p7 are
     CACC vehicles driven by acc-attack (experiment.xml). They start 20.5 m apart at 25 m/s
     (minGap 2.5 m + 0.6 s * 25 m/s + 3 m, a little open). SUMO only moves them: every speed is
     imposed. -->
<routes>
    <vType id="platoon" carFollowModel="Krauss" sigma="0" length="5" minGap="2.5" maxSpeed="30"
           accel="3" decel="5" emergencyDecel="9" tau="0.6" speedFactor="1" speedDev="0"
           collisionMinGapFactor="0"/>
    <route id="road" edges="road"/>
    <vehicle id="p0" type="platoon" route="road" depart="0" departPos="800" departSpeed="25" departLane="0"/>
    <vehicle id="p1" type="platoon" route="road" depart="0" departPos="774.5" departSpeed="25" departLane="0"/>
    <vehicle id="p2" type="platoon" route="road" depart="0" departPos="749" departSpeed="25" departLane="0"/>
    <vehicle id="p3" type="platoon" route="road" depart="0" departPos="723.5" departSpeed="25" departLane="0"/>
    <vehicle id="p4" type="platoon" route="road" depart="0" departPos="698" departSpeed="25" departLane="0"/>
    <vehicle id="p5" type="platoon" route="road" depart="0" departPos="672.5" departSpeed="25" departLane="0"/>
    <vehicle id="p6" type="platoon" route="road" depart="0" departPos="647" departSpeed="25" departLane="0"/>
    <vehicle id="p7" type="platoon" route="road" depart="0" departPos="621.5" departSpeed="25" departLane="0"/>
</routes>
