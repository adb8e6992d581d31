# Sources of the Highway SIMD / fixed-point engine (real-time engine issue).
# target_sources(rt_resample PRIVATE ...)
