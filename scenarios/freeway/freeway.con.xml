<?xml version="1.0" encoding="UTF-8"?>
<!-- Lane-to-lane connections at the two junctions of the merge (lane 0 = rightmost).
     ramp_join: the ramp feeds the acceleration lane merge_0, the mainline shifts one lane left.
     accel_end: merge_1..3 continue as main_out_0..2; merge_0 (acceleration lane) ends. -->
<connections>
    <connection from="ramp"    to="merge"    fromLane="0" toLane="0"/>
    <connection from="main_in" to="merge"    fromLane="0" toLane="1"/>
    <connection from="main_in" to="merge"    fromLane="1" toLane="2"/>
    <connection from="main_in" to="merge"    fromLane="2" toLane="3"/>
    <connection from="merge"   to="main_out" fromLane="1" toLane="0"/>
    <connection from="merge"   to="main_out" fromLane="2" toLane="1"/>
    <connection from="merge"   to="main_out" fromLane="3" toLane="2"/>
</connections>
