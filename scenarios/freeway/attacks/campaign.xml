<?xml version="1.0" encoding="UTF-8"?>
<!-- A campaign with one attack of each window kind on disjoint targets (five ACC vehicles each,
     all ACC in experiment_campaign.xml; main.N departs at about N s and needs about 370 s to
     the end). The random and periodic windows outlast a target's trip: each target is attacked
     while it is on the road. In a plain SUMO run with seed 1, the fixed window [340, 640) lies within the trips of
     all five of its targets, and the trigger targets enter "merge" at about 480-530 s. -->
<attacks>
    <!-- Random intermittent: seeded on/off process, mean on 20 s, mean off 40 s; in C (g1' = -0.5). -->
    <attack id="random" type="additive" spacing="-0.5*s"
            vehicles="main.100 main.110 main.120 main.130 main.140"
            begin="0" end="900" meanOn="20" meanOff="40" seed="5"/>
    <!-- Periodic: Case-2-like (in C), on for 30 s of every 60 s within [200, 800) s. -->
    <attack id="periodic" type="additive" spacing="0.4*sin(s) - 0.5*s" relativeSpeed="0.4*sin(dv) - 0.5*dv"
            vehicles="main.200 main.210 main.220 main.230 main.240"
            begin="200" end="800" period="60" duty="0.5"/>
    <!-- Fixed window: Case-3-like (in C, g' = -0.9) during [340, 640) s. -->
    <attack id="stealthy" type="additive" spacing="-0.9*s" relativeSpeed="-0.9*dv"
            vehicles="main.300 main.310 main.320 main.330 main.340"
            begin="340" end="640"/>
    <!-- Triggered: Case-3-like for 60 s from the moment each target enters the merge section. -->
    <attack id="trigger" type="additive" spacing="-0.9*s" relativeSpeed="-0.9*dv"
            vehicles="main.400 main.410 main.420 main.430 main.440"
            triggerEdge="merge" duration="60"/>
</attacks>
