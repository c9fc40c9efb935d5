<?xml version="1.0" encoding="UTF-8"?>
<!-- Triggered window: the first 3 ACC departures are attacked for 60 s from the moment each
     enters the merge section ("merge", km 2.2-2.8, where ramp vehicles cut in); Case-3-like, in C. -->
<attacks>
    <attack id="trigger" type="additive" spacing="-0.9*s" relativeSpeed="-0.9*dv"
            count="3" triggerEdge="merge" duration="60"/>
</attacks>
