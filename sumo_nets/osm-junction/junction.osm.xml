<?xml version="1.0" encoding="UTF-8"?>
<osm version="0.6" generator="densemerge scripts/osm-junction.py">
  <node id="1" version="1" lat="50.0033687" lon="7.9790371"/>
  <node id="2" version="1" lat="50.0029345" lon="7.9804347"/>
  <node id="3" version="1" lat="50.0025302" lon="7.9818322"/>
  <node id="4" version="1" lat="50.0021559" lon="7.9832297"/>
  <node id="5" version="1" lat="50.0018116" lon="7.9846272"/>
  <node id="6" version="1" lat="50.0014972" lon="7.9860248"/>
  <node id="7" version="1" lat="50.0012127" lon="7.9874223"/>
  <node id="8" version="1" lat="50.0009582" lon="7.9888198"/>
  <node id="9" version="1" lat="50.0007336" lon="7.9902173"/>
  <node id="10" version="1" lat="50.0005390" lon="7.9916149"/>
  <node id="11" version="1" lat="50.0003743" lon="7.9930124"/>
  <node id="12" version="1" lat="50.0002395" lon="7.9944099"/>
  <node id="13" version="1" lat="50.0001347" lon="7.9958074"/>
  <node id="14" version="1" lat="50.0000599" lon="7.9972050"/>
  <node id="15" version="1" lat="50.0000150" lon="7.9986025"/>
  <node id="16" version="1" lat="50.0000000" lon="8.0000000"/>
  <node id="17" version="1" lat="50.0000150" lon="8.0013975"/>
  <node id="18" version="1" lat="50.0000599" lon="8.0027950"/>
  <node id="19" version="1" lat="50.0001347" lon="8.0041926"/>
  <node id="20" version="1" lat="50.0002395" lon="8.0055901"/>
  <node id="21" version="1" lat="50.0003743" lon="8.0069876"/>
  <node id="22" version="1" lat="50.0005390" lon="8.0083851"/>
  <node id="23" version="1" lat="50.0007336" lon="8.0097827"/>
  <node id="24" version="1" lat="50.0009582" lon="8.0111802"/>
  <node id="25" version="1" lat="50.0012127" lon="8.0125777"/>
  <node id="26" version="1" lat="50.0014972" lon="8.0139752"/>
  <node id="27" version="1" lat="50.0018116" lon="8.0153728"/>
  <node id="28" version="1" lat="50.0021559" lon="8.0167703"/>
  <node id="29" version="1" lat="50.0025302" lon="8.0181678"/>
  <node id="30" version="1" lat="50.0029345" lon="8.0195653"/>
  <node id="31" version="1" lat="50.0033687" lon="8.0209629"/>
  <node id="32" version="1" lat="50.0038328" lon="8.0223604"/>
  <node id="33" version="1" lat="50.0043269" lon="8.0237579"/>
  <node id="34" version="1" lat="50.0048509" lon="8.0251554"/>
  <node id="35" version="1" lat="50.0054048" lon="8.0265530"/>
  <node id="36" version="1" lat="50.0059887" lon="8.0279505"/>
  <node id="37" version="1" lat="50.0066026" lon="8.0293480"/>
  <node id="38" version="1" lat="50.0072464" lon="8.0307455"/>
  <node id="39" version="1" lat="50.0079201" lon="8.0321431"/>
  <node id="40" version="1" lat="50.0086238" lon="8.0335406"/>
  <node id="41" version="1" lat="50.0093574" lon="8.0349381"/>
  <node id="42" version="1" lat="49.9985627" lon="7.9902173"/>
  <node id="43" version="1" lat="49.9991466" lon="7.9930124"/>
  <node id="44" version="1" lat="49.9996227" lon="7.9958074"/>
  <node id="45" version="1" lat="49.9998563" lon="7.9979037"/>
  <node id="46" version="1" lat="49.9999551" lon="7.9991615"/>
  <node id="47" version="1" lat="49.9964068" lon="7.9874223"/>
  <node id="48" version="1" lat="50.0030028" lon="8.0121633"/>
  <node id="49" version="1" lat="50.0008041" lon="8.0133035"/>
  <node id="50" version="1" lat="49.9983156" lon="8.0145940"/>
  <node id="51" version="1" lat="50.0007279" lon="8.0133318"/>
  <node id="52" version="1" lat="50.0006497" lon="8.0133391"/>
  <node id="53" version="1" lat="50.0005720" lon="8.0133252"/>
  <node id="54" version="1" lat="50.0004969" lon="8.0132904"/>
  <node id="55" version="1" lat="50.0004269" lon="8.0132360"/>
  <node id="56" version="1" lat="50.0003640" lon="8.0131634"/>
  <node id="57" version="1" lat="50.0003102" lon="8.0130750"/>
  <node id="58" version="1" lat="50.0002670" lon="8.0129733"/>
  <node id="59" version="1" lat="50.0002359" lon="8.0128616"/>
  <node id="60" version="1" lat="50.0002177" lon="8.0127431"/>
  <node id="61" version="1" lat="50.0002130" lon="8.0126215"/>
  <node id="62" version="1" lat="50.0002220" lon="8.0125005"/>
  <node id="63" version="1" lat="50.0002443" lon="8.0123838"/>
  <node id="64" version="1" lat="50.0002793" lon="8.0122748"/>
  <node id="65" version="1" lat="50.0003260" lon="8.0121770"/>
  <node id="66" version="1" lat="50.0003828" lon="8.0120932"/>
  <node id="67" version="1" lat="50.0004481" lon="8.0120261"/>
  <node id="68" version="1" lat="50.0005200" lon="8.0119777"/>
  <node id="69" version="1" lat="50.0005961" lon="8.0119494"/>
  <node id="70" version="1" lat="50.0006743" lon="8.0119421"/>
  <node id="71" version="1" lat="50.0007521" lon="8.0119560"/>
  <node id="72" version="1" lat="50.0008271" lon="8.0119907"/>
  <node id="73" version="1" lat="50.0008971" lon="8.0120452"/>
  <node id="74" version="1" lat="50.0009600" lon="8.0121178"/>
  <node id="75" version="1" lat="50.0010138" lon="8.0122062"/>
  <node id="76" version="1" lat="50.0010570" lon="8.0123079"/>
  <node id="77" version="1" lat="50.0013495" lon="8.0134626"/>
  <node id="78" version="1" lat="50.0031276" lon="7.9788496"/>
  <node id="79" version="1" lat="50.0026903" lon="7.9802574"/>
  <node id="80" version="1" lat="50.0022830" lon="7.9816655"/>
  <node id="81" version="1" lat="50.0019057" lon="7.9830740"/>
  <node id="82" version="1" lat="50.0015586" lon="7.9844829"/>
  <node id="83" version="1" lat="50.0012415" lon="7.9858922"/>
  <node id="84" version="1" lat="50.0009546" lon="7.9873018"/>
  <node id="85" version="1" lat="50.0006978" lon="7.9887118"/>
  <node id="86" version="1" lat="50.0004712" lon="7.9901221"/>
  <node id="87" version="1" lat="50.0002747" lon="7.9915326"/>
  <node id="88" version="1" lat="50.0001085" lon="7.9929435"/>
  <node id="89" version="1" lat="49.9999724" lon="7.9943545"/>
  <node id="90" version="1" lat="49.9998666" lon="7.9957657"/>
  <node id="91" version="1" lat="49.9997910" lon="7.9971771"/>
  <node id="92" version="1" lat="49.9997456" lon="7.9985885"/>
  <node id="93" version="1" lat="49.9997305" lon="8.0000000"/>
  <node id="94" version="1" lat="49.9997456" lon="8.0014115"/>
  <node id="95" version="1" lat="49.9997910" lon="8.0028229"/>
  <node id="96" version="1" lat="49.9998666" lon="8.0042343"/>
  <node id="97" version="1" lat="49.9999724" lon="8.0056455"/>
  <node id="98" version="1" lat="50.0001085" lon="8.0070565"/>
  <node id="99" version="1" lat="50.0002747" lon="8.0084674"/>
  <node id="100" version="1" lat="50.0004712" lon="8.0098779"/>
  <node id="101" version="1" lat="50.0006978" lon="8.0112882"/>
  <node id="102" version="1" lat="50.0009546" lon="8.0126982"/>
  <node id="103" version="1" lat="50.0012415" lon="8.0141078"/>
  <node id="104" version="1" lat="50.0015586" lon="8.0155171"/>
  <node id="105" version="1" lat="50.0019057" lon="8.0169260"/>
  <node id="106" version="1" lat="50.0022830" lon="8.0183345"/>
  <node id="107" version="1" lat="50.0026903" lon="8.0197426"/>
  <node id="108" version="1" lat="50.0031276" lon="8.0211504"/>
  <node id="109" version="1" lat="50.0035950" lon="8.0225577"/>
  <node id="110" version="1" lat="50.0040924" lon="8.0239646"/>
  <node id="111" version="1" lat="50.0046198" lon="8.0253711"/>
  <node id="112" version="1" lat="50.0051772" lon="8.0267773"/>
  <node id="113" version="1" lat="50.0057645" lon="8.0281830"/>
  <node id="114" version="1" lat="50.0063818" lon="8.0295884"/>
  <node id="115" version="1" lat="50.0070291" lon="8.0309935"/>
  <node id="116" version="1" lat="50.0077062" lon="8.0323981"/>
  <node id="117" version="1" lat="50.0084133" lon="8.0338025"/>
  <node id="118" version="1" lat="50.0091504" lon="8.0352065"/>
  <node id="119" version="1" lat="50.0030794" lon="7.9788121"/>
  <node id="120" version="1" lat="50.0026414" lon="7.9802219"/>
  <node id="121" version="1" lat="50.0022335" lon="7.9816321"/>
  <node id="122" version="1" lat="50.0018557" lon="7.9830429"/>
  <node id="123" version="1" lat="50.0015080" lon="7.9844540"/>
  <node id="124" version="1" lat="50.0011904" lon="7.9858657"/>
  <node id="125" version="1" lat="50.0009030" lon="7.9872777"/>
  <node id="126" version="1" lat="50.0006457" lon="7.9886902"/>
  <node id="127" version="1" lat="50.0004187" lon="7.9901030"/>
  <node id="128" version="1" lat="50.0002219" lon="7.9915162"/>
  <node id="129" version="1" lat="50.0000553" lon="7.9929297"/>
  <node id="130" version="1" lat="49.9999190" lon="7.9943434"/>
  <node id="131" version="1" lat="49.9998130" lon="7.9957574"/>
  <node id="132" version="1" lat="49.9997372" lon="7.9971715"/>
  <node id="133" version="1" lat="49.9996918" lon="7.9985857"/>
  <node id="134" version="1" lat="49.9996766" lon="8.0000000"/>
  <node id="135" version="1" lat="49.9996918" lon="8.0014143"/>
  <node id="136" version="1" lat="49.9997372" lon="8.0028285"/>
  <node id="137" version="1" lat="49.9998130" lon="8.0042426"/>
  <node id="138" version="1" lat="49.9999190" lon="8.0056566"/>
  <node id="139" version="1" lat="50.0000553" lon="8.0070703"/>
  <node id="140" version="1" lat="50.0002219" lon="8.0084838"/>
  <node id="141" version="1" lat="50.0004187" lon="8.0098970"/>
  <node id="142" version="1" lat="50.0006457" lon="8.0113098"/>
  <node id="143" version="1" lat="50.0009030" lon="8.0127223"/>
  <node id="144" version="1" lat="50.0011904" lon="8.0141343"/>
  <node id="145" version="1" lat="50.0015080" lon="8.0155460"/>
  <node id="146" version="1" lat="50.0018557" lon="8.0169571"/>
  <node id="147" version="1" lat="50.0022335" lon="8.0183679"/>
  <node id="148" version="1" lat="50.0026414" lon="8.0197781"/>
  <node id="149" version="1" lat="50.0030794" lon="8.0211879"/>
  <node id="150" version="1" lat="50.0035474" lon="8.0225971"/>
  <node id="151" version="1" lat="50.0040455" lon="8.0240059"/>
  <node id="152" version="1" lat="50.0045736" lon="8.0254143"/>
  <node id="153" version="1" lat="50.0051316" lon="8.0268221"/>
  <node id="154" version="1" lat="50.0057197" lon="8.0282296"/>
  <node id="155" version="1" lat="50.0063377" lon="8.0296365"/>
  <node id="156" version="1" lat="50.0069856" lon="8.0310431"/>
  <node id="157" version="1" lat="50.0076635" lon="8.0324492"/>
  <node id="158" version="1" lat="50.0083713" lon="8.0338549"/>
  <node id="159" version="1" lat="50.0091090" lon="8.0352602"/>
  <way id="1" version="1">
    <nd ref="1"/>
    <nd ref="2"/>
    <nd ref="3"/>
    <nd ref="4"/>
    <nd ref="5"/>
    <nd ref="6"/>
    <nd ref="7"/>
    <nd ref="8"/>
    <nd ref="9"/>
    <nd ref="10"/>
    <nd ref="11"/>
    <nd ref="12"/>
    <nd ref="13"/>
    <nd ref="14"/>
    <nd ref="15"/>
    <nd ref="16"/>
    <tag k="highway" v="motorway"/>
    <tag k="lanes" v="3"/>
    <tag k="oneway" v="yes"/>
    <tag k="maxspeed" v="100"/>
  </way>
  <way id="2" version="1">
    <nd ref="16"/>
    <nd ref="17"/>
    <nd ref="18"/>
    <nd ref="19"/>
    <nd ref="20"/>
    <nd ref="21"/>
    <nd ref="22"/>
    <nd ref="23"/>
    <nd ref="24"/>
    <nd ref="25"/>
    <nd ref="26"/>
    <tag k="highway" v="motorway"/>
    <tag k="lanes" v="3"/>
    <tag k="oneway" v="yes"/>
    <tag k="maxspeed" v="100"/>
  </way>
  <way id="3" version="1">
    <nd ref="26"/>
    <nd ref="27"/>
    <nd ref="28"/>
    <nd ref="29"/>
    <nd ref="30"/>
    <nd ref="31"/>
    <nd ref="32"/>
    <nd ref="33"/>
    <nd ref="34"/>
    <nd ref="35"/>
    <nd ref="36"/>
    <nd ref="37"/>
    <nd ref="38"/>
    <nd ref="39"/>
    <nd ref="40"/>
    <nd ref="41"/>
    <tag k="highway" v="motorway"/>
    <tag k="lanes" v="3"/>
    <tag k="oneway" v="yes"/>
    <tag k="maxspeed" v="100"/>
  </way>
  <way id="4" version="1">
    <nd ref="42"/>
    <nd ref="43"/>
    <nd ref="44"/>
    <nd ref="45"/>
    <nd ref="46"/>
    <nd ref="16"/>
    <tag k="maxspeed" v="80"/>
    <tag k="highway" v="motorway_link"/>
    <tag k="lanes" v="1"/>
    <tag k="oneway" v="yes"/>
  </way>
  <way id="5" version="1">
    <nd ref="47"/>
    <nd ref="42"/>
    <tag k="highway" v="tertiary"/>
    <tag k="maxspeed" v="70"/>
    <tag k="sidewalk" v="both"/>
    <tag k="cycleway" v="lane"/>
  </way>
  <way id="6" version="1">
    <nd ref="48"/>
    <nd ref="49"/>
    <tag k="highway" v="secondary"/>
    <tag k="lanes" v="2"/>
    <tag k="maxspeed" v="50"/>
    <tag k="sidewalk" v="both"/>
  </way>
  <way id="7" version="1">
    <nd ref="49"/>
    <nd ref="50"/>
    <tag k="highway" v="secondary"/>
    <tag k="lanes" v="2"/>
    <tag k="maxspeed" v="50"/>
    <tag k="sidewalk" v="both"/>
  </way>
  <way id="8" version="1">
    <nd ref="49"/>
    <nd ref="51"/>
    <nd ref="52"/>
    <nd ref="53"/>
    <nd ref="54"/>
    <nd ref="55"/>
    <nd ref="56"/>
    <nd ref="57"/>
    <nd ref="58"/>
    <nd ref="59"/>
    <nd ref="60"/>
    <nd ref="61"/>
    <nd ref="62"/>
    <nd ref="63"/>
    <nd ref="64"/>
    <nd ref="65"/>
    <nd ref="66"/>
    <nd ref="67"/>
    <nd ref="68"/>
    <nd ref="69"/>
    <nd ref="70"/>
    <nd ref="71"/>
    <nd ref="72"/>
    <nd ref="73"/>
    <nd ref="74"/>
    <nd ref="75"/>
    <nd ref="76"/>
    <nd ref="77"/>
    <nd ref="26"/>
    <tag k="maxspeed" v="40"/>
    <tag k="highway" v="motorway_link"/>
    <tag k="lanes" v="1"/>
    <tag k="oneway" v="yes"/>
  </way>
  <way id="9" version="1">
    <nd ref="78"/>
    <nd ref="79"/>
    <nd ref="80"/>
    <nd ref="81"/>
    <nd ref="82"/>
    <nd ref="83"/>
    <nd ref="84"/>
    <nd ref="85"/>
    <nd ref="86"/>
    <nd ref="87"/>
    <nd ref="88"/>
    <nd ref="89"/>
    <nd ref="90"/>
    <nd ref="91"/>
    <nd ref="92"/>
    <nd ref="93"/>
    <nd ref="94"/>
    <nd ref="95"/>
    <nd ref="96"/>
    <nd ref="97"/>
    <nd ref="98"/>
    <nd ref="99"/>
    <nd ref="100"/>
    <nd ref="101"/>
    <nd ref="102"/>
    <nd ref="103"/>
    <nd ref="104"/>
    <nd ref="105"/>
    <nd ref="106"/>
    <nd ref="107"/>
    <nd ref="108"/>
    <nd ref="109"/>
    <nd ref="110"/>
    <nd ref="111"/>
    <nd ref="112"/>
    <nd ref="113"/>
    <nd ref="114"/>
    <nd ref="115"/>
    <nd ref="116"/>
    <nd ref="117"/>
    <nd ref="118"/>
    <tag k="highway" v="footway"/>
  </way>
  <way id="10" version="1">
    <nd ref="119"/>
    <nd ref="120"/>
    <nd ref="121"/>
    <nd ref="122"/>
    <nd ref="123"/>
    <nd ref="124"/>
    <nd ref="125"/>
    <nd ref="126"/>
    <nd ref="127"/>
    <nd ref="128"/>
    <nd ref="129"/>
    <nd ref="130"/>
    <nd ref="131"/>
    <nd ref="132"/>
    <nd ref="133"/>
    <nd ref="134"/>
    <nd ref="135"/>
    <nd ref="136"/>
    <nd ref="137"/>
    <nd ref="138"/>
    <nd ref="139"/>
    <nd ref="140"/>
    <nd ref="141"/>
    <nd ref="142"/>
    <nd ref="143"/>
    <nd ref="144"/>
    <nd ref="145"/>
    <nd ref="146"/>
    <nd ref="147"/>
    <nd ref="148"/>
    <nd ref="149"/>
    <nd ref="150"/>
    <nd ref="151"/>
    <nd ref="152"/>
    <nd ref="153"/>
    <nd ref="154"/>
    <nd ref="155"/>
    <nd ref="156"/>
    <nd ref="157"/>
    <nd ref="158"/>
    <nd ref="159"/>
    <tag k="highway" v="cycleway"/>
  </way>
</osm>
