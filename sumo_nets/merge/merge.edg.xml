<?xml version="1.0" encoding="UTF-8"?>
<!-- Lane 0 is the rightmost lane. On "merge", lane 0 is the ego lane and lane 1
     the target lane; the target lane continues as lane 0 of "downstream". -->
<edges>
    <edge id="upstream"   from="entry"      to="zone_start" numLanes="1" speed="13.89" width="3.7"/>
    <edge id="merge"      from="zone_start" to="zone_end"   numLanes="2" speed="13.89" width="3.7"/>
    <edge id="downstream" from="zone_end"   to="exit"       numLanes="1" speed="13.89" width="3.7"/>
</edges>
