<?xml version="1.0" encoding="UTF-8"?>
<!-- Lane speed 33.34 m/s >= IDM v0 = 30, so SUMO's desired speed is the vType maxSpeed. -->
<edges>
    <edge id="road" from="start" to="end" numLanes="1" speed="33.34"/>
</edges>
