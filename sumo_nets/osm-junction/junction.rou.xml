<?xml version="1.0" encoding="UTF-8"?>
<!-- Peak demand on the osm-junction motorway: 1,700 veh/h on each of its three
     lanes (about 10 % trucks), 250 veh/h on each ramp. Cars drive at their
     speed factor times the 100 km/h limit, trucks at most 90 km/h. -->
<routes>
    <vType id="car" vClass="passenger" length="4.8" width="1.9" minGap="2.5" carFollowModel="IDM" accel="2.0" decel="4.5" tau="1.2" speedFactor="normc(1.0,0.1,0.7,1.3)"/>
    <vType id="truck" vClass="truck" length="12.0" width="2.5" minGap="2.5" carFollowModel="IDM" accel="1.0" decel="4.0" tau="1.5" maxSpeed="25" speedFactor="normc(1.0,0.05,0.8,1.2)"/>
    <route id="main" edges="1 2-AddedOnRampEdge 2 3-AddedOnRampEdge 3"/>
    <route id="from_ramp" edges="4 2-AddedOnRampEdge 2 3-AddedOnRampEdge 3"/>
    <route id="from_loop" edges="8 3-AddedOnRampEdge 3"/>
    <flow id="truck_0" type="truck" route="main" begin="0" end="86400" vehsPerHour="450" departLane="0" departSpeed="desired"/>
    <flow id="car_0" type="car" route="main" begin="0" end="86400" vehsPerHour="1250" departLane="0" departSpeed="desired"/>
    <flow id="car_1" type="car" route="main" begin="0" end="86400" vehsPerHour="1600" departLane="1" departSpeed="desired"/>
    <flow id="truck_1" type="truck" route="main" begin="0" end="86400" vehsPerHour="100" departLane="1" departSpeed="desired"/>
    <flow id="car_2" type="car" route="main" begin="0" end="86400" vehsPerHour="1700" departLane="2" departSpeed="desired"/>
    <flow id="ramp" type="car" route="from_ramp" begin="0" end="86400" vehsPerHour="250" departSpeed="desired"/>
    <flow id="loop" type="car" route="from_loop" begin="0" end="86400" vehsPerHour="250" departSpeed="desired"/>
</routes>
