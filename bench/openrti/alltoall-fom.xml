<?xml version="1.0" encoding="utf-8"?>
<!-- The FOM of bench/openrti/alltoall.cpp: one object class, one timestamp-ordered attribute. -->
<objectModel xmlns="http://standards.ieee.org/IEEE1516-2010">
  <objects>
    <objectClass>
      <name>HLAobjectRoot</name>
      <objectClass>
        <name>Member</name>
        <sharing>PublishSubscribe</sharing>
        <attribute>
          <name>State</name>
          <transportation>HLAreliable</transportation>
          <order>TimeStamp</order>
        </attribute>
      </objectClass>
    </objectClass>
  </objects>
</objectModel>
