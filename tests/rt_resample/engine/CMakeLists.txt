# Suites of the SIMD / fixed-point engine (each a SIMD suite compared with the reference).
