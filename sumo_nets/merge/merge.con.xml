<?xml version="1.0" encoding="UTF-8"?>
<!-- The target lane is continuous; the ego lane (merge_0) has no successor. -->
<connections>
    <connection from="upstream" to="merge"      fromLane="0" toLane="1"/>
    <connection from="merge"    to="downstream" fromLane="1" toLane="0"/>
</connections>
