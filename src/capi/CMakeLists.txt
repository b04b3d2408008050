target_sources(ft_core PRIVATE capi_info.cpp capi_tracker.cpp firewall.cpp )
