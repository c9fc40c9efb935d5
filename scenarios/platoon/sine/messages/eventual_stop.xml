<?xml version="1.0" encoding="UTF-8"?>
<!-- Message-attack catalogue (docs/platoon.md): from 50 s to 60 s every beacon p4 receives
     says p3 has stopped (speed 0, acceleration 0) where its last beacon before 50 s put it
     (F2MD's EventualStop). -->
<attacks>
    <attack id="eventualStop" message="eventualStop" vehicles="p4" begin="50" end="60"/>
</attacks>
