target_sources(ft_core PRIVATE osc_writer.cpp sender_url.cpp unity_pose.cpp vmc_packets.cpp opentrack_packet.cpp
               osf_packet.cpp sender.cpp sender_hub.cpp)
