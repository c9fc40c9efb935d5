<?xml version="1.0" encoding="UTF-8"?>
<!-- Freeway campaign: one attack of each window kind (attacks/campaign.xml), each on its own five
     ACC vehicles, so no vehicle ever has two attacks. The ACC fleet is given by id here (not by a
     seeded share) so that the campaign's targets are ACC by construction: 40 vehicles of the
     mainline flow, ten in each of four departure blocks (main.N departs at about N s); the
     multiples of 10 are attacked, the others are unattacked ACC references. Their vType stays the
     one SUMO drew from "humans" (with seed 1 all 40 are "hdv"; main.205 and main.215 were trucks,
     hence main.206 and main.216). -->
<experiment>
    <sumo config="freeway.sumocfg" step-length="0.1" end="900" seed="1"/>
    <controller id="ovrv" model="OVRV" k1="0.02" k2="0.13" eta="21.51" tau="1.71"
                accelMax="1.4" decelMax="2.5" speedMax="30" sensorRange="200" supervisor="sumo"/>
    <acc vehicles="main.100 main.105 main.110 main.115 main.120 main.125 main.130 main.135 main.140 main.145
                 main.200 main.206 main.210 main.216 main.220 main.225 main.230 main.235 main.240 main.245
                 main.300 main.305 main.310 main.315 main.320 main.325 main.330 main.335 main.340 main.345
                 main.400 main.405 main.410 main.415 main.420 main.425 main.430 main.435 main.440 main.445"
         controller="ovrv"/>
    <attacks file="attacks/campaign.xml"/>
    <output trajectories="acc" period="1"/>
</experiment>
