<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-22T12:51:11.990982+00:00 by Eclipse SUMO netconvert 1.28.0
<netconvertConfiguration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <osm-files value="/work/main/sumo_nets/osm-junction/junction.osm.xml"/>
    </input>

    <output>
        <output-file value="/work/main/sumo_nets/osm-junction/junction.net.xml"/>
        <output.street-names value="true"/>
    </output>

    <projection>
        <proj.utm value="true"/>
    </projection>

    <processing>
        <geometry.remove value="true"/>
    </processing>

    <ramp_guessing>
        <ramps.guess value="true"/>
        <ramps.ramp-length value="250"/>
    </ramp_guessing>

    <junctions>
        <no-turnarounds value="true"/>
        <junctions.join value="true"/>
    </junctions>

    <formats>
        <osm.bike-access value="true"/>
        <osm.sidewalks value="true"/>
    </formats>

</netconvertConfiguration>
-->

<net version="1.20" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="-426819.79,-5538722.45" convBoundary="0.00,0.00,4053.76,1394.85" origBoundary="7.978812,49.996407,8.035260,50.009357" projParameter="+proj=utm +zone=32 +ellps=WGS84 +datum=WGS84 +units=m +no_defs"/>

    <type id="highway.cycleway" priority="1" numLanes="1" speed="5.56" allow="bicycle" oneway="0" width="2.00"/>
    <type id="highway.footway" priority="1" numLanes="1" speed="2.78" allow="pedestrian" oneway="1" width="2.00"/>
    <type id="highway.motorway" priority="14" numLanes="2" speed="39.44" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" oneway="1"/>
    <type id="highway.motorway_link" priority="9" numLanes="1" speed="22.22" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" oneway="1"/>
    <type id="highway.secondary" priority="11" numLanes="1" speed="27.78" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" oneway="0"/>
    <type id="highway.tertiary" priority="10" numLanes="1" speed="22.22" disallow="tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" oneway="0"/>

    <edge id=":16_0" function="internal">
        <lane id=":16_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="2.92" shape="1512.19,384.22 1515.21,384.17"/>
        <lane id=":16_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="2.92" shape="1512.28,387.41 1515.20,387.37"/>
        <lane id=":16_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="2.92" shape="1512.38,390.61 1515.19,390.57"/>
    </edge>
    <edge id=":16_3" function="internal">
        <lane id=":16_3_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="25.00" length="3.13" shape="1512.09,381.03 1515.22,380.97"/>
    </edge>
    <edge id=":2-AddedOnRampNode_0" function="internal">
        <lane id=":2-AddedOnRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="8.00" shape="1759.81,391.32 1767.79,391.88"/>
        <lane id=":2-AddedOnRampNode_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="8.00" shape="1759.58,394.52 1767.56,395.07"/>
        <lane id=":2-AddedOnRampNode_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="8.00" shape="1759.36,397.71 1767.34,398.27"/>
    </edge>
    <edge id=":26_0" function="internal">
        <lane id=":26_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="3.04" shape="2516.84,536.99 2519.83,537.94"/>
        <lane id=":26_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="3.04" shape="2515.91,540.05 2518.81,540.97"/>
        <lane id=":26_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="3.04" shape="2514.99,543.12 2517.80,544.01"/>
    </edge>
    <edge id=":26_3" function="internal">
        <lane id=":26_3_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="19.45" length="3.23" shape="2517.74,534.01 2520.84,534.90"/>
    </edge>
    <edge id=":3-AddedOnRampNode_0" function="internal">
        <lane id=":3-AddedOnRampNode_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="8.00" shape="2750.29,620.30 2757.72,623.28"/>
        <lane id=":3-AddedOnRampNode_0_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="8.00" shape="2749.10,623.27 2756.53,626.25"/>
        <lane id=":3-AddedOnRampNode_0_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="8.00" shape="2747.91,626.25 2755.34,629.22"/>
    </edge>
    <edge id=":42_0" function="internal">
        <lane id=":42_0_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="9.76" length="4.95" shape="814.19,238.80 815.25,239.58 816.25,239.60 817.39,239.41 818.86,239.57"/>
    </edge>
    <edge id=":49_0" function="internal">
        <lane id=":49_0_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="10.56" shape="2478.09,438.86 2474.88,448.92"/>
    </edge>
    <edge id=":49_1" function="internal">
        <lane id=":49_1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="6.87" length="5.27" shape="2478.09,438.86 2475.94,443.67"/>
    </edge>
    <edge id=":49_4" function="internal">
        <lane id=":49_4_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="6.87" length="12.35" shape="2475.94,443.67 2473.70,444.87 2471.38,442.47 2468.98,436.45"/>
    </edge>
    <edge id=":49_2" function="internal">
        <lane id=":49_2_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="12.50" length="12.25" shape="2471.83,447.95 2472.35,444.44 2471.64,441.88 2470.31,439.47 2468.98,436.45"/>
    </edge>
    <edge id=":49_3" function="internal">
        <lane id=":49_3_0" index="0" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="10.56" shape="2471.83,447.95 2475.04,437.89"/>
    </edge>

    <edge id="-10" from="159" to="119" priority="1" type="highway.cycleway" shape="4053.76,1366.93 3952.00,1286.21 3850.26,1208.82 3748.53,1134.76 3646.81,1064.03 3545.10,996.63 3443.40,932.55 3341.71,871.83 3240.02,814.43 3138.34,760.37 3036.68,709.65 2935.01,662.28 2833.36,618.25 2731.71,577.58 2630.07,540.25 2528.44,506.27 2426.83,475.65 2325.23,448.38 2223.65,424.48 2122.08,403.95 2020.54,386.77 1919.02,372.96 1817.53,362.52 1716.07,355.44 1614.66,351.75 1513.28,351.41 1411.94,354.46 1310.66,360.86 1209.43,370.65 1108.26,383.80 1007.15,400.32 906.10,420.20 805.12,443.45 704.21,470.06 603.37,500.03 502.62,533.36 401.93,570.04 301.33,610.08 200.80,653.46 100.36,700.18 0.00,750.26">
        <lane id="-10_0" index="0" allow="bicycle" speed="5.56" length="4370.89" width="2.00" shape="4053.14,1367.71 3951.39,1287.00 3849.66,1209.62 3747.95,1135.57 3646.25,1064.86 3544.56,997.47 3442.88,933.40 3341.21,872.69 3239.54,815.31 3137.88,761.26 3036.25,710.55 2934.60,663.19 2832.98,619.17 2731.35,578.51 2629.74,541.19 2528.14,507.22 2426.56,476.61 2324.99,449.35 2223.44,425.46 2121.90,404.93 2020.39,387.76 1918.90,373.95 1817.44,363.52 1716.02,356.44 1614.64,352.75 1513.29,352.41 1411.99,355.46 1310.74,361.86 1209.54,371.64 1108.41,384.79 1007.33,401.30 906.31,421.18 805.36,444.42 704.48,471.02 603.67,500.98 502.95,534.30 402.29,570.97 301.71,611.00 201.21,654.37 100.79,701.08 0.45,751.15"/>
    </edge>
    <edge id="-5" from="42" to="47" priority="10" type="highway.tertiary">
        <lane id="-5_0" index="0" allow="pedestrian" speed="19.44" length="316.17" width="2.00" shape="809.79,242.58 603.78,2.74"/>
        <lane id="-5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="316.17" shape="811.76,240.89 605.76,1.04"/>
    </edge>
    <edge id="-6" from="49" to="48" priority="11" type="highway.secondary">
        <lane id="-6_0" index="0" allow="pedestrian" speed="13.89" length="274.23" width="2.00" shape="2477.35,449.71 2393.85,710.92"/>
        <lane id="-6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="274.23" shape="2474.88,448.92 2391.37,710.13"/>
    </edge>
    <edge id="-7" from="50" to="49" priority="11" type="highway.secondary">
        <lane id="-7_0" index="0" allow="pedestrian" speed="13.89" length="264.74" width="2.00" shape="2561.17,187.49 2480.57,439.66"/>
        <lane id="-7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="264.74" shape="2558.69,186.70 2478.09,438.86"/>
    </edge>
    <edge id="1" from="1" to="16" priority="14" type="highway.motorway" spreadType="center" shape="16.56,782.20 116.06,732.56 215.59,686.25 315.17,643.27 414.80,603.63 514.48,567.32 614.20,534.33 713.97,504.68 813.78,478.35 913.65,455.36 1013.55,435.70 1113.50,419.37 1213.50,406.37 1313.54,396.71 1413.63,390.38 1513.76,387.37">
        <lane id="1_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="1561.00" shape="15.13,779.34 114.67,729.68 214.28,683.33 313.94,640.31 413.66,600.64 513.43,564.30 613.24,531.28 713.11,501.60 813.01,475.24 912.98,452.23 1012.98,432.55 1113.04,416.20 1213.14,403.19 1313.29,393.52 1413.48,387.18 1512.19,384.22"/>
        <lane id="1_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="1561.00" shape="16.56,782.20 116.06,732.56 215.59,686.25 315.17,643.27 414.80,603.63 514.48,567.32 614.20,534.33 713.97,504.68 813.78,478.35 913.65,455.36 1013.55,435.70 1113.50,419.37 1213.50,406.37 1313.54,396.71 1413.63,390.38 1512.28,387.41"/>
        <lane id="1_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="1561.00" shape="17.99,785.06 117.45,735.44 216.90,689.17 316.40,646.23 415.94,606.62 515.53,570.34 615.16,537.38 714.83,507.76 814.55,481.46 914.32,458.49 1014.12,438.85 1113.96,422.54 1213.86,409.55 1313.79,399.90 1413.78,393.58 1512.38,390.61"/>
    </edge>
    <edge id="10" from="119" to="159" priority="1" type="highway.cycleway" shape="0.00,750.26 100.36,700.18 200.80,653.46 301.33,610.08 401.93,570.04 502.62,533.36 603.37,500.03 704.21,470.06 805.12,443.45 906.10,420.20 1007.15,400.32 1108.26,383.80 1209.43,370.65 1310.66,360.86 1411.94,354.46 1513.28,351.41 1614.66,351.75 1716.07,355.44 1817.53,362.52 1919.02,372.96 2020.54,386.77 2122.08,403.95 2223.65,424.48 2325.23,448.38 2426.83,475.65 2528.44,506.27 2630.07,540.25 2731.71,577.58 2833.36,618.25 2935.01,662.28 3036.68,709.65 3138.34,760.37 3240.02,814.43 3341.71,871.83 3443.40,932.55 3545.10,996.63 3646.81,1064.03 3748.53,1134.76 3850.26,1208.82 3952.00,1286.21 4053.76,1366.93">
        <lane id="10_0" index="0" allow="bicycle" speed="5.56" length="4373.16" width="2.00" shape="-0.45,749.37 99.93,699.28 200.39,652.55 300.95,609.16 401.57,569.11 502.29,532.42 603.07,499.08 703.94,469.10 804.88,442.48 905.89,419.22 1006.97,399.34 1108.11,382.81 1209.32,369.66 1310.58,359.86 1411.89,353.46 1513.27,350.41 1614.68,350.75 1716.12,354.44 1817.62,361.52 1919.14,371.97 2020.69,385.78 2122.26,402.97 2223.86,423.50 2325.47,447.41 2427.10,474.69 2528.74,505.32 2630.40,539.31 2732.07,576.65 2833.74,617.33 2935.42,661.37 3037.11,708.75 3138.80,759.48 3240.50,813.55 3342.21,870.97 3443.92,931.70 3545.64,995.79 3647.37,1063.20 3749.11,1133.95 3850.86,1208.02 3952.61,1285.42 4054.38,1366.15"/>
    </edge>
    <edge id="2" from="2-AddedOnRampNode" to="26" priority="14" type="highway.motorway" spreadType="center" shape="1763.57,394.80 1814.42,398.34 1914.73,408.66 2015.08,422.31 2115.47,439.29 2215.92,459.60 2316.40,483.25 2416.92,510.22 2517.49,540.53">
        <lane id="2_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="764.07" shape="1767.79,391.88 1814.70,395.15 1915.11,405.48 2015.56,419.15 2116.05,436.14 2216.60,456.47 2317.18,480.15 2417.80,507.14 2516.84,536.99"/>
        <lane id="2_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="764.07" shape="1767.56,395.07 1814.42,398.34 1914.73,408.66 2015.08,422.31 2115.47,439.29 2215.92,459.60 2316.40,483.25 2416.92,510.22 2515.91,540.05"/>
        <lane id="2_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="764.07" shape="1767.34,398.27 1814.14,401.53 1914.35,411.84 2014.60,425.47 2114.89,442.44 2215.24,462.73 2315.62,486.35 2416.04,513.30 2514.99,543.12"/>
    </edge>
    <edge id="2-AddedOnRampEdge" from="16" to="2-AddedOnRampNode" priority="14" type="highway.motorway" spreadType="center" shape="1513.77,385.77 1613.96,386.10 1714.23,389.75 1763.68,393.20">
        <lane id="2-AddedOnRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="244.67" acceleration="1" shape="1515.22,380.97 1614.06,381.30 1714.49,384.96 1760.03,388.13"/>
        <lane id="2-AddedOnRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="244.67" shape="1515.21,384.17 1613.99,384.50 1714.32,388.15 1759.81,391.32"/>
        <lane id="2-AddedOnRampEdge_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="244.67" shape="1515.20,387.37 1613.93,387.70 1714.15,391.35 1759.58,394.52"/>
        <lane id="2-AddedOnRampEdge_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="244.67" shape="1515.19,390.57 1613.87,390.90 1713.98,394.55 1759.36,397.71"/>
    </edge>
    <edge id="3" from="3-AddedOnRampNode" to="41" priority="14" type="highway.motorway" spreadType="center" shape="2752.82,624.76 2819.45,651.43 2920.19,695.07 3020.97,742.03 3121.79,792.32 3222.65,845.95 3323.56,902.90 3424.51,963.18 3525.49,1026.79 3626.52,1093.75 3727.59,1164.03 3828.70,1237.63 3929.85,1314.58 4031.03,1394.85">
        <lane id="3_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="1494.05" shape="2757.72,623.28 2820.68,648.48 2921.50,692.15 3022.36,739.15 3123.26,789.48 3224.19,843.14 3325.17,900.13 3426.18,960.45 3527.23,1024.10 3628.32,1091.10 3729.45,1161.42 3830.61,1235.06 3931.81,1312.05 4033.02,1392.34"/>
        <lane id="3_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="1494.05" shape="2756.53,626.25 2819.45,651.43 2920.19,695.07 3020.97,742.03 3121.79,792.32 3222.65,845.95 3323.56,902.90 3424.51,963.18 3525.49,1026.79 3626.52,1093.75 3727.59,1164.03 3828.70,1237.63 3929.85,1314.58 4031.03,1394.85"/>
        <lane id="3_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="1494.05" shape="2755.34,629.22 2818.22,654.38 2918.88,697.99 3019.58,744.91 3120.32,795.16 3221.11,848.76 3321.95,905.67 3422.84,965.91 3523.75,1029.48 3624.72,1096.40 3725.73,1166.64 3826.79,1240.20 3927.89,1317.11 4029.04,1397.36"/>
    </edge>
    <edge id="3-AddedOnRampEdge" from="26" to="3-AddedOnRampNode" priority="14" type="highway.motorway" spreadType="center" shape="2518.00,539.01 2618.64,572.66 2719.33,609.64 2753.41,623.28">
        <lane id="3-AddedOnRampEdge_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="244.70" acceleration="1" shape="2520.84,534.90 2620.23,568.13 2721.05,605.15 2751.48,617.33"/>
        <lane id="3-AddedOnRampEdge_1" index="1" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="244.70" shape="2519.83,537.94 2619.17,571.15 2719.91,608.14 2750.29,620.30"/>
        <lane id="3-AddedOnRampEdge_2" index="2" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="244.70" shape="2518.81,540.97 2618.11,574.17 2718.76,611.13 2749.10,623.27"/>
        <lane id="3-AddedOnRampEdge_3" index="3" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="27.78" length="244.70" shape="2517.80,544.01 2617.05,577.19 2717.61,614.12 2747.91,626.25"/>
    </edge>
    <edge id="4" from="42" to="16" priority="9" type="highway.motorway_link" spreadType="center" shape="810.52,236.99 1011.71,299.21 1212.73,349.45 1363.31,373.40 1453.60,383.18 1513.78,380.97">
        <lane id="4_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="22.22" length="710.89" shape="818.86,239.57 1011.71,299.21 1212.73,349.45 1363.31,373.40 1453.60,383.18 1512.09,381.03"/>
    </edge>
    <edge id="5" from="47" to="42" priority="10" type="highway.tertiary">
        <lane id="5_0" index="0" allow="pedestrian" speed="19.44" length="316.17" width="2.00" shape="610.16,-2.74 816.16,237.11"/>
        <lane id="5_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="19.44" length="316.17" shape="608.18,-1.04 814.19,238.80"/>
    </edge>
    <edge id="6" from="48" to="49" priority="11" type="highway.secondary">
        <lane id="6_0" index="0" allow="pedestrian" speed="13.89" length="274.23" width="2.00" shape="2385.85,708.36 2469.35,447.15"/>
        <lane id="6_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="274.23" shape="2388.33,709.15 2471.83,447.95"/>
    </edge>
    <edge id="7" from="49" to="50" priority="11" type="highway.secondary">
        <lane id="7_0" index="0" allow="pedestrian" speed="13.89" length="264.74" width="2.00" shape="2472.56,437.10 2553.17,184.93"/>
        <lane id="7_1" index="1" disallow="pedestrian tram rail_urban rail rail_electric rail_fast ship container cable_car subway aircraft wheelchair scooter drone" speed="13.89" length="264.74" shape="2475.04,437.89 2555.65,185.72"/>
    </edge>
    <edge id="8" from="49" to="26" priority="9" type="highway.motorway_link" spreadType="center" shape="2468.34,464.11 2470.25,455.61 2470.66,446.91 2469.55,438.28 2466.95,429.96 2462.95,422.23 2457.65,415.31 2451.24,409.41 2443.89,404.70 2435.83,401.35 2427.32,399.44 2418.59,399.03 2409.94,400.15 2401.61,402.74 2393.85,406.73 2386.91,412.02 2380.98,418.41 2376.27,425.73 2372.91,433.77 2370.99,442.26 2370.58,450.96 2371.69,459.60 2374.29,467.91 2378.30,475.64 2383.59,482.56 2390.01,488.46 2397.36,493.17 2480.54,524.59 2519.52,534.46">
        <lane id="8_0" index="0" allow="private emergency authority army vip passenger hov taxi bus coach delivery truck trailer motorcycle evehicle custom1 custom2" speed="11.11" length="325.88" shape="2468.98,436.45 2466.95,429.96 2462.95,422.23 2457.65,415.31 2451.24,409.41 2443.89,404.70 2435.83,401.35 2427.32,399.44 2418.59,399.03 2409.94,400.15 2401.61,402.74 2393.85,406.73 2386.91,412.02 2380.98,418.41 2376.27,425.73 2372.91,433.77 2370.99,442.26 2370.58,450.96 2371.69,459.60 2374.29,467.91 2378.30,475.64 2383.59,482.56 2390.01,488.46 2397.36,493.17 2480.54,524.59 2517.74,534.01"/>
    </edge>
    <edge id="9" from="78" to="118" priority="1" type="highway.footway" spreadType="center" shape="2.76,755.58 102.98,705.59 203.27,658.93 303.64,615.60 404.08,575.64 504.59,539.02 605.18,505.75 705.84,475.83 806.56,449.27 907.35,426.06 1008.22,406.22 1109.13,389.73 1210.11,376.60 1311.14,366.84 1412.22,360.44 1513.36,357.41 1614.54,357.73 1715.75,361.43 1817.01,368.49 1918.30,378.91 2019.62,392.69 2120.98,409.83 2222.35,430.34 2323.76,454.20 2425.18,481.41 2526.62,511.98 2628.08,545.90 2729.55,583.17 2831.04,623.79 2932.54,667.75 3034.06,715.05 3135.59,765.70 3237.13,819.68 3338.68,877.00 3440.25,937.66 3541.83,1001.65 3643.43,1068.98 3745.04,1139.64 3846.66,1213.62 3948.31,1290.93 4049.97,1371.59">
        <lane id="9_0" index="0" allow="pedestrian" speed="2.78" length="4365.06" width="2.00" shape="2.76,755.58 102.98,705.59 203.27,658.93 303.64,615.60 404.08,575.64 504.59,539.02 605.18,505.75 705.84,475.83 806.56,449.27 907.35,426.06 1008.22,406.22 1109.13,389.73 1210.11,376.60 1311.14,366.84 1412.22,360.44 1513.36,357.41 1614.54,357.73 1715.75,361.43 1817.01,368.49 1918.30,378.91 2019.62,392.69 2120.98,409.83 2222.35,430.34 2323.76,454.20 2425.18,481.41 2526.62,511.98 2628.08,545.90 2729.55,583.17 2831.04,623.79 2932.54,667.75 3034.06,715.05 3135.59,765.70 3237.13,819.68 3338.68,877.00 3440.25,937.66 3541.83,1001.65 3643.43,1068.98 3745.04,1139.64 3846.66,1213.62 3948.31,1290.93 4049.97,1371.59"/>
    </edge>

    <junction id="1" type="dead_end" x="16.56" y="782.20" incLanes="" intLanes="" shape="18.70,786.50 14.42,777.90"/>
    <junction id="118" type="dead_end" x="4049.97" y="1371.59" incLanes="9_0" intLanes="" shape="4050.59,1370.81 4049.35,1372.37"/>
    <junction id="119" type="dead_end" x="0.00" y="750.26" incLanes="-10_0" intLanes="" shape="0.00,750.26 0.89,752.05 0.00,750.26"/>
    <junction id="159" type="dead_end" x="4053.76" y="1366.93" incLanes="10_0" intLanes="" shape="4053.76,1366.93 4055.00,1365.36 4053.76,1366.93"/>
    <junction id="16" type="priority" x="1513.76" y="387.37" incLanes="1_0 1_1 1_2 4_0" intLanes=":16_0_0 :16_0_1 :16_0_2 :16_3_0" shape="1515.18,392.17 1515.23,379.37 1512.04,379.43 1512.43,392.21">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="2-AddedOnRampNode" type="priority" x="1763.57" y="394.80" incLanes="2-AddedOnRampEdge_0 2-AddedOnRampEdge_1 2-AddedOnRampEdge_2 2-AddedOnRampEdge_3" intLanes=":2-AddedOnRampNode_0_0 :2-AddedOnRampNode_0_1 :2-AddedOnRampNode_0_2" shape="1767.23,399.86 1767.90,390.29 1764.93,389.25 1763.11,387.58 1761.91,386.90 1760.14,386.54 1759.25,399.31">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="26" type="priority" x="2517.49" y="540.53" incLanes="2_0 2_1 2_2 8_0" intLanes=":26_0_0 :26_0_1 :26_0_2 :26_3_0" shape="2517.29,545.52 2521.35,533.39 2518.20,532.48 2514.53,544.65">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="0000" foes="0000" cont="0"/>
        <request index="2" response="0000" foes="0000" cont="0"/>
        <request index="3" response="0000" foes="0000" cont="0"/>
    </junction>
    <junction id="3-AddedOnRampNode" type="priority" x="2752.82" y="624.76" incLanes="3-AddedOnRampEdge_0 3-AddedOnRampEdge_1 3-AddedOnRampEdge_2 3-AddedOnRampEdge_3" intLanes=":3-AddedOnRampNode_0_0 :3-AddedOnRampNode_0_1 :3-AddedOnRampNode_0_2" shape="2754.75,630.70 2758.31,621.79 2755.81,619.89 2754.58,617.74 2753.65,616.73 2752.08,615.85 2747.32,627.73">
        <request index="0" response="000" foes="000" cont="0"/>
        <request index="1" response="000" foes="000" cont="0"/>
        <request index="2" response="000" foes="000" cont="0"/>
    </junction>
    <junction id="41" type="dead_end" x="4031.03" y="1394.85" incLanes="3_0 3_1 3_2" intLanes="" shape="4034.01,1391.09 4028.05,1398.61"/>
    <junction id="42" type="priority" x="810.52" y="236.99" incLanes="5_0 5_1" intLanes=":42_0_0" shape="818.38,241.10 819.33,238.04 818.30,237.68 817.96,237.50 817.65,237.26 817.33,236.93 816.92,236.46 809.03,243.23 811.82,243.98 813.16,243.00 814.62,241.83 816.32,241.02">
        <request index="0" response="0" foes="0" cont="0"/>
    </junction>
    <junction id="47" type="dead_end" x="606.97" y="0.00" incLanes="-5_0 -5_1" intLanes="" shape="606.97,0.00 603.03,3.39 606.97,0.00"/>
    <junction id="48" type="dead_end" x="2389.85" y="709.64" incLanes="-6_0 -6_1" intLanes="" shape="2389.85,709.64 2394.80,711.22 2389.85,709.64"/>
    <junction id="49" type="priority" x="2468.34" y="464.11" incLanes="-7_0 -7_1 6_0 6_1" intLanes=":49_0_0 :49_4_0 :49_2_0 :49_3_0" shape="2481.52,439.96 2471.61,436.79 2471.33,437.39 2471.18,437.46 2471.04,437.39 2470.90,437.16 2470.76,436.78 2467.20,436.13 2467.96,438.35 2468.59,440.06 2469.02,441.49 2469.18,442.93 2468.99,444.63 2468.40,446.85 2478.30,450.02">
        <request index="0" response="0000" foes="0000" cont="0"/>
        <request index="1" response="1100" foes="1100" cont="1"/>
        <request index="2" response="0000" foes="0010" cont="0"/>
        <request index="3" response="0000" foes="0010" cont="0"/>
    </junction>
    <junction id="50" type="dead_end" x="2557.17" y="186.21" incLanes="7_0 7_1" intLanes="" shape="2557.17,186.21 2552.22,184.63 2557.17,186.21"/>
    <junction id="78" type="dead_end" x="2.76" y="755.58" incLanes="" intLanes="" shape="3.21,756.47 2.31,754.69"/>

    <junction id=":49_4_0" type="internal" x="2475.94" y="443.67" incLanes=":49_1_0 6_1" intLanes=":49_2_0 :49_3_0"/>

    <connection from="-7" to="-6" fromLane="1" toLane="1" via=":49_0_0" dir="s" state="M"/>
    <connection from="-7" to="8" fromLane="1" toLane="0" via=":49_1_0" dir="l" state="m"/>
    <connection from="1" to="2-AddedOnRampEdge" fromLane="0" toLane="1" via=":16_0_0" dir="s" state="M"/>
    <connection from="1" to="2-AddedOnRampEdge" fromLane="1" toLane="2" via=":16_0_1" dir="s" state="M"/>
    <connection from="1" to="2-AddedOnRampEdge" fromLane="2" toLane="3" via=":16_0_2" dir="s" state="M"/>
    <connection from="2" to="3-AddedOnRampEdge" fromLane="0" toLane="1" via=":26_0_0" dir="s" state="M"/>
    <connection from="2" to="3-AddedOnRampEdge" fromLane="1" toLane="2" via=":26_0_1" dir="s" state="M"/>
    <connection from="2" to="3-AddedOnRampEdge" fromLane="2" toLane="3" via=":26_0_2" dir="s" state="M"/>
    <connection from="2-AddedOnRampEdge" to="2" fromLane="1" toLane="0" via=":2-AddedOnRampNode_0_0" dir="s" state="M"/>
    <connection from="2-AddedOnRampEdge" to="2" fromLane="2" toLane="1" via=":2-AddedOnRampNode_0_1" dir="s" state="M"/>
    <connection from="2-AddedOnRampEdge" to="2" fromLane="3" toLane="2" via=":2-AddedOnRampNode_0_2" dir="s" state="M"/>
    <connection from="3-AddedOnRampEdge" to="3" fromLane="1" toLane="0" via=":3-AddedOnRampNode_0_0" dir="s" state="M"/>
    <connection from="3-AddedOnRampEdge" to="3" fromLane="2" toLane="1" via=":3-AddedOnRampNode_0_1" dir="s" state="M"/>
    <connection from="3-AddedOnRampEdge" to="3" fromLane="3" toLane="2" via=":3-AddedOnRampNode_0_2" dir="s" state="M"/>
    <connection from="4" to="2-AddedOnRampEdge" fromLane="0" toLane="0" via=":16_3_0" dir="s" state="M"/>
    <connection from="5" to="4" fromLane="1" toLane="0" via=":42_0_0" dir="s" state="M"/>
    <connection from="6" to="8" fromLane="1" toLane="0" via=":49_2_0" dir="s" state="M"/>
    <connection from="6" to="7" fromLane="1" toLane="1" via=":49_3_0" dir="s" state="M"/>
    <connection from="8" to="3-AddedOnRampEdge" fromLane="0" toLane="0" via=":26_3_0" dir="s" state="M"/>

    <connection from=":16_0" to="2-AddedOnRampEdge" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":16_0" to="2-AddedOnRampEdge" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":16_0" to="2-AddedOnRampEdge" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":16_3" to="2-AddedOnRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":2-AddedOnRampNode_0" to="2" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":2-AddedOnRampNode_0" to="2" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":2-AddedOnRampNode_0" to="2" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":26_0" to="3-AddedOnRampEdge" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":26_0" to="3-AddedOnRampEdge" fromLane="1" toLane="2" dir="s" state="M"/>
    <connection from=":26_0" to="3-AddedOnRampEdge" fromLane="2" toLane="3" dir="s" state="M"/>
    <connection from=":26_3" to="3-AddedOnRampEdge" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":3-AddedOnRampNode_0" to="3" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":3-AddedOnRampNode_0" to="3" fromLane="1" toLane="1" dir="s" state="M"/>
    <connection from=":3-AddedOnRampNode_0" to="3" fromLane="2" toLane="2" dir="s" state="M"/>
    <connection from=":42_0" to="4" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":49_0" to="-6" fromLane="0" toLane="1" dir="s" state="M"/>
    <connection from=":49_1" to="8" fromLane="0" toLane="0" via=":49_4_0" dir="l" state="m"/>
    <connection from=":49_4" to="8" fromLane="0" toLane="0" dir="l" state="M"/>
    <connection from=":49_2" to="8" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from=":49_3" to="7" fromLane="0" toLane="1" dir="s" state="M"/>

</net>
