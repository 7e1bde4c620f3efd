<?xml version="1.0" encoding="UTF-8"?>
<!-- Congested demand on the two-lane main road of sumo_nets/twolane (a SUMO
     route file as a user would write it; scenarios/routes.toml loads it with
     traffic.source = "routes"). Cars and 10 % trucks of 12 m on both main
     lanes, IDM with desired speeds drawn by SUMO around 6 m/s (cars, ±10 %) and 5.5 m/s (trucks, ±5 %), SUMO's LC2013 lane changes. -->
<routes>
    <vType id="car" vClass="passenger" length="4.8" width="1.9" minGap="1.5" carFollowModel="IDM" accel="1.5" decel="2.0" tau="0.5" speedFactor="normc(0.4320,0.0432,0.2592,0.6048)"/>
    <vType id="truck" vClass="truck" length="12.0" width="2.5" minGap="2.0" carFollowModel="IDM" accel="1.0" decel="2.0" tau="0.8" speedFactor="normc(0.3960,0.0198,0.2376,0.5544)"/>
    <route id="main" edges="upstream merge downstream"/>
    <flow id="car_right" type="car" route="main" begin="0" end="3600" vehsPerHour="1620" departLane="0" departPos="last" departSpeed="max"/>
    <flow id="truck_right" type="truck" route="main" begin="0" end="3600" vehsPerHour="180" departLane="0" departPos="last" departSpeed="max"/>
    <flow id="car_left" type="car" route="main" begin="0" end="3600" vehsPerHour="1620" departLane="1" departPos="last" departSpeed="max"/>
    <flow id="truck_left" type="truck" route="main" begin="0" end="3600" vehsPerHour="180" departLane="1" departPos="last" departSpeed="max"/>
</routes>
