<?xml version="1.0" encoding="UTF-8"?>
<experiment>
    <sumo config="@PAPER@/paper.sumocfg" step-length="0.1" end="200"/>
    <controller id="övrv" model="OVRV"/>
    <acc vehicles="v2" controller="övrv"/>
    <detector id="d&#xDFFF;" type="rdc" threshold="0.5"/>
</experiment>
<experiment/>
