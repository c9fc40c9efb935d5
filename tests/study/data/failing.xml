<?xml version="1.0" encoding="UTF-8"?>
<!-- Run 1 (vlead = 45) fails: the leader runs off the road. Runs 0 and 2 succeed. -->
<study experiment="leader_experiment.xml">
    <parameter name="vlead" values="21 45 20"/>
    <engine name="ode"/>
</study>
