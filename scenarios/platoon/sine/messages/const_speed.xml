<?xml version="1.0" encoding="UTF-8"?>
<!-- Message-attack catalogue (docs/platoon.md): from 50 s to 60 s every beacon p4 receives
     claims p3 drives 3 m/s faster than it does (F2MD's ConstSpeedOffset). -->
<attacks>
    <attack id="constSpeedOffset" message="constSpeedOffset" messageValue="3" vehicles="p4"
            begin="50" end="60"/>
</attacks>
