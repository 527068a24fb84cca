%YAML:1.0
---ML:1.0
---
# The simulatML:1.0
-
 -T#-he simula%YAML:1.0
---
# The simulatoned 
# The simulatML:1.0
-
 -T#-he simula%YAML:1.0
---
# The simulatoned 4