<?xml version="1.0" encoding="UTF-8"?>
<!-- Message-attack catalogue (docs/platoon.md): from 50 s to 60 s every beacon p4 receives
     carries p3's speed and acceleration of its last beacon before 50 s, as if fresh. -->
<attacks>
    <attack id="freeze" message="freeze" vehicles="p4" begin="50" end="60"/>
</attacks>
