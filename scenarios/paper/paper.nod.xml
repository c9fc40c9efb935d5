<?xml version="1.0" encoding="UTF-8"?>
<!-- A straight single-lane road, 8 km: long enough for 200 s at 30 m/s from 600 m. -->
<nodes>
    <node id="start" x="0" y="0"/>
    <node id="end" x="8000" y="0"/>
</nodes>
