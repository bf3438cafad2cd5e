<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS (2.14, Jazzy) participant profile: this host only, over UDPv4 on the loopback interface,
  without Fast DDS's shared-memory transport. What ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST reaches
  (unicast discovery to 127.0.0.1, up to 32 participants per domain, no multicast), but
  rmw_fastrtps adds shared memory under LOCALHOST itself, and a SIGKILLed participant can block a
  live publisher's publish() in it (benchmarks/dds_kill_stall.py). Use it with the default range:
    export ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET
    export FASTRTPS_DEFAULT_PROFILES_FILE=$WBC_ROOT/config/dds/loopback_udp.xml
-->
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>loopback_udpv4</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>32</maxInitialPeersRange>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="wbc_loopback_udpv4" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>loopback_udpv4</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
          <!-- discovery on 127.0.0.1 only: no multicast socket (the loopback has no multicast) -->
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
