# The quality bench (core issue).
