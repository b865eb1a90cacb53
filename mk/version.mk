# The build's version, baked into it2nav and it2sim so every result can say
# what produced it: `git describe --always --dirty` ("unknown" outside a
# checkout), in $(VERSION_H). Rewritten at every make only when it changed,
# so a new commit rebuilds what includes it and nothing else does.
#
# Variables for other fragments:
#   VERSION_INC   -I flag for #include "it2nav_version.h"

VERSION_H   := $(HOST)/gen/version/it2nav_version.h
VERSION_INC := -I$(dir $(VERSION_H))
$(shell scripts/version-header $(VERSION_H))
