<?xml version="1.0" encoding="UTF-8"?>
<!-- Lane indices count from the right (lane 0 is the rightmost).
     Mainline lane speed 33.34 m/s (120 km/h) >= IDM v0 = 30 m/s, so a human's desired speed is
     min(vType maxSpeed, 33.34 * speedFactor): the vType maxSpeed unless speedFactor < 0.9.
     "merge" (km 2.2-2.8) has 4 lanes: lane 0 is the acceleration lane fed by the ramp, lanes
     1-2-3 carry main_in's lanes 0-1-2 (freeway.con.xml); lane 0 has no successor, so ramp
     vehicles must change left within 600 m (with a 300 m lane, or with LC2013's default
     lcAssertive 1 instead of the vTypes' 2, the right lane broke down at 4000 + 600 veh/h in
     plain SUMO). The ramp is signed 80 km/h (22.22 m/s); its shape ends parallel to the
     mainline 9.6 m to the right of the node line, which puts its lane's centre on merge_0's
     (11.2 m), so the junction stays a straight 3 m cross-section. -->
<edges>
    <edge id="main_in"  from="west"       to="ramp_join" numLanes="3" speed="33.34" priority="3"/>
    <edge id="ramp"     from="ramp_start" to="ramp_join" numLanes="1" speed="22.22" priority="1"
          shape="1600,-80 2000,-12 2100,-9.6 2200,-9.6"/>
    <edge id="merge"    from="ramp_join"  to="accel_end" numLanes="4" speed="33.34" priority="3"/>
    <edge id="main_out" from="accel_end"  to="east"      numLanes="3" speed="33.34" priority="3"/>
</edges>
