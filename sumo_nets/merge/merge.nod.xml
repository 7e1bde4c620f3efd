<?xml version="1.0" encoding="UTF-8"?>
<!-- Lane-drop merge: a one-lane main road gains the ego lane on its right at
     zone_start; the ego lane ends at zone_end (a 200 m merge zone). -->
<nodes>
    <node id="entry"      x="-1000.0" y="0.0" type="priority"/>
    <node id="zone_start" x="0.0"     y="0.0" type="priority" radius="0"/>
    <node id="zone_end"   x="200.0"   y="0.0" type="priority" radius="0"/>
    <node id="exit"       x="1200.0"  y="0.0" type="priority"/>
</nodes>
