<?xml version="1.0" encoding="UTF-8"?>
<!-- Test control only: a participant with Fast DDS's untouched defaults (built-in transports,
     multicast discovery on every interface). loopback_only_test.sh runs it inside its own network
     namespace to prove its counters see the traffic gwnav's profiles must never send. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="fastdds_defaults">
      <rtps/>
    </participant>
  </profiles>
</dds>
