<?xml version="1.0" encoding="UTF-8"?>
<!-- The published C-IDM world's main-lane traffic (Bouton et al., ITSC 2019)
     for the point merge: every car drives IDM with T = 1.5 s, s0 = 2 m,
     a = b = 2 m/s², and a desired speed drawn per car from 4, 5 and 6 m/s
     (SUMO draws the vType per vehicle under the episode's seed). The flow
     saturates the lane: each car is inserted behind the last as soon as it
     fits, so the lane is as dense as IDM lets it be, in platoons behind the
     slow cars. Used by scenarios/cidm-published.toml. -->
<routes>
    <vTypeDistribution id="main">
        <vType id="idm_4" probability="1" vClass="passenger" length="4.8" width="1.9" minGap="2.0" carFollowModel="IDM" accel="2.0" decel="2.0" tau="1.5" maxSpeed="4.0" speedFactor="1" speedDev="0"/>
        <vType id="idm_5" probability="1" vClass="passenger" length="4.8" width="1.9" minGap="2.0" carFollowModel="IDM" accel="2.0" decel="2.0" tau="1.5" maxSpeed="5.0" speedFactor="1" speedDev="0"/>
        <vType id="idm_6" probability="1" vClass="passenger" length="4.8" width="1.9" minGap="2.0" carFollowModel="IDM" accel="2.0" decel="2.0" tau="1.5" maxSpeed="6.0" speedFactor="1" speedDev="0"/>
    </vTypeDistribution>
    <route id="main" edges="upstream merge downstream"/>
    <flow id="main" type="main" route="main" begin="0" end="86400" vehsPerHour="3600" departLane="0" departPos="700" departSpeed="desired"/>
</routes>
