# Sources of the double reference path (core issue). target_sources(rt_resample PRIVATE ...)
