<?xml version="1.0" encoding="UTF-8"?>
<!-- Demand of the freeway scenario: one hour (0-3600 s) of random (Poisson) arrivals,
     mainline 4000 veh/h over 3 lanes (1333 veh/h/lane) + on-ramp 600 veh/h = 4600 veh/h
     (1533 veh/h/lane) downstream of the merge. These IDM humans carry about 1800 veh/h/lane
     in theory. In plain SUMO runs of 1800 s, 4800 + 600 veh/h jammed the right lane of the
     merge (4-5 m/s from 10 min on); 4000 + 600 stays fluid (20-25 m/s in every merge lane), and
     with 20 % of larger-gap vehicles standing in for OVRV (IDM with minGap 21.51, tau 1.71)
     it slows at the merge (10-21 m/s) but no queue reaches the entrance.
     Flows draw their vType from the distribution "humans"; acc-attack switches a seeded share of
     the departures to the vType "acc" (the experiment's <acc share=... setType="acc">). -->
<routes>
    <!-- IDM human passenger car, seed Table 1 (s0 = minGap, T = tau, a = accel, b = decel).
         speedDev 0.05: desired speed min(30, 33.34 * speedFactor), speedFactor ~ N(1, 0.05).
         emergencyDecel 9 is SUMO's passenger default (IDM braking is capped there).
         lcAssertive 2 (LC2013 default 1: accepts gaps half as large) lets ramp vehicles merge
         and right-lane vehicles move left; with 1 the right lane jams at the merge. -->
    <vType id="hdv" vClass="passenger" carFollowModel="IDM" length="5" minGap="2" maxSpeed="30"
           accel="1.4" decel="2" emergencyDecel="9" tau="1.5" delta="4" speedFactor="1" speedDev="0.05"
           lcAssertive="2" probability="0.95" color="yellow"/>
    <!-- IDM truck: longer, slower, weaker; 5 % of the human traffic. -->
    <vType id="truck" vClass="truck" carFollowModel="IDM" length="12" minGap="2.5" maxSpeed="25"
           accel="1" decel="2" emergencyDecel="7" tau="1.5" delta="4" speedFactor="1" speedDev="0.05"
           lcAssertive="2" probability="0.05" color="grey"/>
    <!-- The human mix every flow draws from (probabilities above). -->
    <vTypeDistribution id="humans" vTypes="hdv truck"/>
    <!-- ACC vehicle: not in the distribution. Its car-following model (Krauss, sigma 0, decel 4.5,
         tau 1) is only the collision-avoidance supervisor of supervisor="sumo": a stopping-
         distance bound on the speed the OVRV controller imposes. acc-attack sets a departure's type to "acc" and
         drives its longitudinal control with the OVRV law (seed Table 2: accelMax 1.4,
         decelMax 2.5); SUMO keeps its lane changes. speedFactor 1, speedDev 0: vType maxSpeed 30.
         Same length as "hdv", so switching a passenger car to it does not move any bumper. -->
    <vType id="acc" vClass="passenger" carFollowModel="Krauss" sigma="0" length="5" minGap="2" maxSpeed="30"
           accel="1.4" decel="4.5" emergencyDecel="9" tau="1" speedFactor="1" speedDev="0"
           lcAssertive="2" color="red"/>

    <route id="mainline" edges="main_in merge main_out"/>
    <route id="onramp"   edges="ramp merge main_out"/>

    <!-- period="exp(r)": exponential headways with rate r [veh/s] (Poisson arrivals, drawn
         from SUMO's seed). 4000 / 3600 = 1.11111 veh/s; 600 / 3600 = 0.16667 veh/s.
         departSpeed="avg" (mean speed on the lane, the maximum on an empty one): with
         departSpeed="max" these IDM vehicles queue at the entrance (123 of 768 waiting after
         600 s, against 0 with "avg"). -->
    <flow id="main" type="humans" route="mainline" begin="0" end="3600" period="exp(1.11111)"
          departLane="best" departSpeed="avg" departPos="base"/>
    <flow id="ramp" type="humans" route="onramp" begin="0" end="3600" period="exp(0.16667)"
          departLane="best" departSpeed="avg" departPos="base"/>
</routes>
