<viewsettings>
    <scheme name="densemerge">
        <background backgroundColor="white" showGrid="0"/>
        <vehicles vehicleMode="0" vehicleQuality="3" vehicle_minSize="1.00" vehicle_exaggeration="1.00" vehicleName_show="0"/>
        <pois poi_exaggeration="1.00" poiName_show="0" poiType_show="1" poiType_size="60.00" poiType_color="255,255,255" poiType_bgColor="0,0,0,200" poiType_constantSize="1"/>
    </scheme>
</viewsettings>
