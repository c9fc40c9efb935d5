<?xml version="1.0" encoding="UTF-8"?>
<!-- vTypes of the grid scenario (source: tools/make_network_scenarios.sh passes this file to
     duarouter and copies these vTypes into grid.rou.xml and grid_small.rou.xml; the .sumocfg
     files do not load it). Same car-following parameters as scenarios/freeway/freeway.rou.xml
     (without its lcAssertive 2, which only the freeway merge needs). -->
<routes>
    <!-- IDM human passenger car, seed Table 1 (s0 = minGap, T = tau, a = accel, b = decel).
         Urban lanes are 13.89 m/s, so the desired speed is 13.89 * speedFactor,
         speedFactor ~ N(1, 0.05). emergencyDecel 9 is SUMO's passenger default. -->
    <vType id="hdv" vClass="passenger" carFollowModel="IDM" length="5" minGap="2" maxSpeed="30"
           accel="1.4" decel="2" emergencyDecel="9" tau="1.5" delta="4" speedFactor="1" speedDev="0.05"
           color="yellow"/>
    <!-- ACC vehicle: no trip uses it. acc-attack sets a departure's type to "acc" and drives its
         longitudinal control with the OVRV law (seed Table 2: accelMax 1.4, decelMax 2.5);
         SUMO keeps its lane changes, right of way and red lights (speed-mode bits 8 and 16). -->
    <vType id="acc" vClass="passenger" carFollowModel="Krauss" sigma="0" length="5" minGap="2" maxSpeed="30"
           accel="1.4" decel="4.5" emergencyDecel="9" tau="1" speedFactor="1" speedDev="0"
           color="red"/>
</routes>
