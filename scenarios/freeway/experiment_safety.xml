<?xml version="1.0" encoding="UTF-8"?>
<!-- The freeway (experiment.xml: 20 % OVRV ACC, supervisor="sumo", 900 s) with surrogate safety
     measures (issue 31): each ACC vehicle's min TTC (true and perceived), TET, TIT and max DRAC
     in summary.json "safety" and its network aggregates, a ttc_s column in trajectories.csv.
     SUMO's SSM device is off here (ssm="false"): with a share rule the ACC vehicles are chosen
     at departure, so the device would have to go on every vehicle; its cost is in
     docs/benchmarks.md. ssm="true" (the default) turns it on. Thresholds are SUMO's defaults;
     range 100 m covers the OVRV's equilibrium spacing (eta + tau v = 72.8 m at 30 m/s).
       acc-attack run scenarios/freeway/experiment_safety.xml -->
<experiment>
    <sumo config="freeway.sumocfg" step-length="0.1" end="900" seed="1"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="200" supervisor="sumo"/>
    <acc share="0.2" seed="7" setType="acc" controller="ovrv"/>
    <attacks file="attacks/baseline.xml"/>
    <output trajectories="acc" period="1"/>
    <safety ttc="3" drac="3.4" pet="2" range="100" ssm="false"/>
</experiment>
