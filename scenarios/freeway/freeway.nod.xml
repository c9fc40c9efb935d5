<?xml version="1.0" encoding="UTF-8"?>
<!-- A straight 3-lane freeway, 9 km from "west" to "east", with one on-ramp.
     The ramp (from "ramp_start", 604 m) joins at km 2.2 ("ramp_join"); its lane continues as a
     600 m acceleration lane that ends at km 2.8 ("accel_end").
     Build: tools/make_network_scenarios.sh (netconvert; the exact command is in freeway.net.xml's header). -->
<nodes>
    <node id="west"       x="0"    y="0"/>
    <node id="ramp_start" x="1600" y="-80"/>
    <node id="ramp_join"  x="2200" y="0" type="priority"/>
    <node id="accel_end"  x="2800" y="0" type="priority"/>
    <node id="east"       x="9000" y="0"/>
</nodes>
