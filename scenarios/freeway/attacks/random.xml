<?xml version="1.0" encoding="UTF-8"?>
<!-- Random intermittent window: every ACC vehicle (vType "acc") is attacked by a seeded on/off
     process with mean on 20 s and mean off 40 s, within [0, 900) s; in C (g1' = -0.5). -->
<attacks>
    <attack id="random" type="additive" spacing="-0.5*s" vType="acc"
            begin="0" end="900" meanOn="20" meanOff="40" seed="5"/>
</attacks>
