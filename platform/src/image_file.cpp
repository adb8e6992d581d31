#include "platform/image_file.h"
