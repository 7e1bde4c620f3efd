<?xml version="1.0" encoding="UTF-8"?>
<!-- Congested demand on the two-lane main road of sumo_nets/twolane (a SUMO
     route file as a user would write it; scenarios/routes.toml loads it with
     traffic.source = "routes"). Cars and 10 % trucks of 12 m on both main
     lanes, IDM with a 6 m/s desired speed (±10 %), SUMO's LC2013 lane changes. -->
<routes>
    <vType id="car" vClass="passenger" length="4.8" width="1.9" minGap="1.5" carFollowModel="IDM" accel="1.5" decel="2.0" tau="0.5" maxSpeed="6.0" speedDev="0.1" laneChangeModel="LC2013"/>
    <vType id="truck" vClass="truck" length="12.0" width="2.5" minGap="2.0" carFollowModel="IDM" accel="1.0" decel="2.0" tau="0.8" maxSpeed="5.5" speedDev="0.05" laneChangeModel="LC2013"/>
    <route id="main" edges="upstream merge downstream"/>
    <flow id="car_right" type="car" route="main" begin="0" end="3600" vehsPerHour="1620" departLane="0" departPos="last" departSpeed="max"/>
    <flow id="truck_right" type="truck" route="main" begin="0" end="3600" vehsPerHour="180" departLane="0" departPos="last" departSpeed="max"/>
    <flow id="car_left" type="car" route="main" begin="0" end="3600" vehsPerHour="1620" departLane="1" departPos="last" departSpeed="max"/>
    <flow id="truck_left" type="truck" route="main" begin="0" end="3600" vehsPerHour="180" departLane="1" departPos="last" departSpeed="max"/>
</routes>
