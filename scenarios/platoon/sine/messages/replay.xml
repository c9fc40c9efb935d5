<?xml version="1.0" encoding="UTF-8"?>
<!-- Message-attack catalogue (docs/platoon.md): from 50 s to 60 s every beacon p4 receives
     carries p3's state of 2 s earlier (0.4 of the sinusoid's 5 s period), as if fresh. -->
<attacks>
    <attack id="replay" message="replay" messageDelay="2" vehicles="p4" begin="50" end="60"/>
</attacks>
