%YAML:1.%rix
   rows: 3
  : 
-ortior