<!-- ringguard's default and test Cyclone DDS configuration (bus/README-dds.md): loopback
     only. Interface lo, no multicast, unicast discovery to 127.0.0.1 with automatic
     participant indices (without the peer and ParticipantIndex auto, discovery silently
     finds nothing on lo). Never add another address here: ringguard's tests and default
     daemon must not put traffic on any other interface. -->
<CycloneDDS xmlns="https://cdds.io/config"><Domain id="any"><General><Interfaces><NetworkInterface name="lo"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>
