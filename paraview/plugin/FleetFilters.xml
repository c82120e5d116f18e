<ServerManagerConfiguration>
  <!-- Fleet's filters for ParaView. Each proxy is one of Fleet's VTK classes (include/fleet/vtk);
       ParaView's usual properties keep the names and defaults of ParaView's own Contour and
       Slice, and Fleet's own (backend, threads, sample rate and mode) sit in a "Fleet" group. -->
  <ProxyGroup name="filters">

    <!-- ================================================================================== -->
    <SourceProxy class="vtkFleetFlyingEdges3D" name="FleetIsosurface" label="Fleet Isosurface">
      <Documentation short_help="Isosurfaces of an image with Fleet's parallel Flying Edges."
                     long_help="Isosurfaces of a 3D image (vtkImageData) with Fleet's parallel Flying Edges: the triangles, normals, gradients and scalars of vtkFlyingEdges3D, case for case, several times faster.">
        Fleet Isosurface computes the isosurfaces of a point scalar array of an image with
        Fleet's Flying Edges core, on every thread. Its output is that of vtkFlyingEdges3D
        (the triangles of vtkMarchingCubes' case table, float points, "Normals" and
        "Gradients"). A sample rate above 1 contours every k-th sample (or the mean of each
        k-block) in place, for a fast low-resolution surface while interacting.
      </Documentation>
      <InputProperty command="SetInputConnection" name="Input">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <InputArrayDomain attribute_type="point" name="input_array" />
        <Documentation>The image to contour (vtkImageData, 3D; a one-sample-thick image gives
        its contour lines).</Documentation>
      </InputProperty>
      <StringVectorProperty command="SetInputArrayToProcess" element_types="int int int int str"
                            label="Contour By" name="SelectInputScalars" number_of_elements="5"
                            animateable="0">
        <ArrayListDomain attribute_type="Scalars" name="array_list">
          <RequiredProperties>
            <Property function="Input" name="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array whose isosurfaces are computed.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty command="SetArrayComponent" default_values="0" name="ArrayComponent"
                         label="Component" number_of_elements="1" panel_visibility="advanced">
        <IntRangeDomain min="0" name="range" />
        <Documentation>The component of a multi-component array to contour.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty command="SetValue" label="Isosurfaces" name="ContourValues"
                            number_of_elements="0" number_of_elements_per_command="1"
                            repeat_command="1" set_number_command="SetNumberOfContours"
                            use_index="1" animateable="1">
        <ArrayRangeDomain name="scalar_range">
          <RequiredProperties>
            <Property function="Input" name="Input" />
            <Property function="ArraySelection" name="SelectInputScalars" />
          </RequiredProperties>
        </ArrayRangeDomain>
        <Documentation>The values at which isosurfaces are computed.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty command="SetComputeNormals" default_values="1" name="ComputeNormals"
                         number_of_elements="1">
        <BooleanDomain name="bool" />
        <Documentation>Write a "Normals" array (from the gradient of the samples, as
        vtkFlyingEdges3D computes them).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty command="SetComputeGradients" default_values="0" name="ComputeGradients"
                         number_of_elements="1">
        <BooleanDomain name="bool" />
        <Documentation>Write a "Gradients" array (the samples' gradient, not normalized).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty command="SetComputeScalars" default_values="1" name="ComputeScalars"
                         number_of_elements="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Write the contour value of each point, as an array named and typed as the
        input's.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty command="SetInterpolateAttributes" default_values="0"
                         name="InterpolateAttributes" number_of_elements="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Interpolate the input's other point arrays onto the surface (colour by any
        array). Not with the averaged sample mode.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty command="SetBackend" default_values="default" name="Backend"
                            number_of_elements="1" panel_visibility="advanced">
        <StringListDomain name="list">
          <String value="default" />
          <String value="tbb" />
          <String value="openmp" />
          <String value="sequential" />
        </StringListDomain>
        <Documentation>Fleet's SMP backend: default (the process-wide one, $FLEET_BACKEND), tbb,
        openmp or sequential. Every backend gives the same output, bit for bit.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty command="SetNumberOfThreads" default_values="0" name="NumberOfThreads"
                         number_of_elements="1" panel_visibility="advanced">
        <IntRangeDomain min="0" max="1024" name="range" />
        <Documentation>Threads for this filter; 0 uses the process-wide setting
        ($FLEET_NUM_THREADS or every core).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty command="SetSampleRate" default_values="1 1 1" name="SampleRate"
                         number_of_elements="3">
        <IntRangeDomain min="1 1 1" name="range" />
        <Documentation>Downsampling factor along each axis (1 1 1: full resolution). Strided, the
        surface is exactly that of vtkExtractVOI with this rate followed by vtkFlyingEdges3D,
        with no copy.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty command="SetSampleMode" default_values="0" name="SampleMode"
                         number_of_elements="1">
        <EnumerationDomain name="enum">
          <Entry text="Strided" value="0" />
          <Entry text="Averaged" value="1" />
        </EnumerationDomain>
        <Documentation>How a sample rate above 1 downsamples: Strided (every k-th sample, in
        place) or Averaged (the mean of each k-block, kept while the input does not change).</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Isosurfaces">
        <Property name="ContourValues" />
      </PropertyGroup>
      <PropertyGroup label="Fleet">
        <Property name="Backend" />
        <Property name="NumberOfThreads" />
        <Property name="SampleRate" />
        <Property name="SampleMode" />
      </PropertyGroup>
      <Hints>
        <Visibility replace_input="2" />
        <ShowInMenu category="Fleet" />
      </Hints>
    </SourceProxy>

    <!-- ================================================================================== -->
    <SourceProxy class="vtkFleetFlyingEdges2D" name="FleetContourLines" label="Fleet Contour Lines">
      <Documentation short_help="Contour lines of a 2D image with Fleet's parallel Flying Edges."
                     long_help="Contour lines of a 2D image with Fleet's Flying Edges 2D core: the line segments of vtkFlyingEdges2D.">
        Fleet Contour Lines computes the contour lines of a point scalar array of a 2D image (a
        slice) with Fleet's 2D Flying Edges core, on every thread: the segments and scalars of
        vtkFlyingEdges2D.
      </Documentation>
      <InputProperty command="SetInputConnection" name="Input">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <InputArrayDomain attribute_type="point" name="input_array" />
        <Documentation>The 2D image to contour.</Documentation>
      </InputProperty>
      <StringVectorProperty command="SetInputArrayToProcess" element_types="int int int int str"
                            label="Contour By" name="SelectInputScalars" number_of_elements="5"
                            animateable="0">
        <ArrayListDomain attribute_type="Scalars" name="array_list">
          <RequiredProperties>
            <Property function="Input" name="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array whose contour lines are computed.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty command="SetArrayComponent" default_values="0" name="ArrayComponent"
                         label="Component" number_of_elements="1" panel_visibility="advanced">
        <IntRangeDomain min="0" name="range" />
        <Documentation>The component of a multi-component array to contour.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty command="SetValue" label="Isolines" name="ContourValues"
                            number_of_elements="0" number_of_elements_per_command="1"
                            repeat_command="1" set_number_command="SetNumberOfContours"
                            use_index="1" animateable="1">
        <ArrayRangeDomain name="scalar_range">
          <RequiredProperties>
            <Property function="Input" name="Input" />
            <Property function="ArraySelection" name="SelectInputScalars" />
          </RequiredProperties>
        </ArrayRangeDomain>
        <Documentation>The values at which contour lines are computed.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty command="SetComputeScalars" default_values="1" name="ComputeScalars"
                         number_of_elements="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Write the contour value of each point.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty command="SetBackend" default_values="default" name="Backend"
                            number_of_elements="1" panel_visibility="advanced">
        <StringListDomain name="list">
          <String value="default" />
          <String value="tbb" />
          <String value="openmp" />
          <String value="sequential" />
        </StringListDomain>
        <Documentation>Fleet's SMP backend: default, tbb, openmp or sequential.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty command="SetNumberOfThreads" default_values="0" name="NumberOfThreads"
                         number_of_elements="1" panel_visibility="advanced">
        <IntRangeDomain min="0" max="1024" name="range" />
        <Documentation>Threads for this filter; 0 uses the process-wide setting.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Isolines">
        <Property name="ContourValues" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="Fleet" />
      </Hints>
    </SourceProxy>

    <!-- ================================================================================== -->
    <SourceProxy class="vtkFleetDiscreteFlyingEdges3D" name="FleetLabelSurfaces"
                 label="Fleet Label Surfaces">
      <Documentation short_help="The surface of every label of a label map, in one pass."
                     long_help="The surfaces of the labels of a 3D label map (segmentation) with Fleet's label core: vtkDiscreteFlyingEdges3D's output, every label in one pass over the volume.">
        Fleet Label Surfaces extracts the boundary surface of each chosen label of a label map
        (an integer image, 0 the background) in one pass over the volume whatever the number of
        labels: the triangles, normals and scalars of vtkDiscreteFlyingEdges3D. With shared
        boundaries, a boundary between two labels is written once, with the pair of labels as a
        cell array.
      </Documentation>
      <InputProperty command="SetInputConnection" name="Input">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <InputArrayDomain attribute_type="point" name="input_array" number_of_components="1" />
        <Documentation>The label map (vtkImageData with an integer point array).</Documentation>
      </InputProperty>
      <StringVectorProperty command="SetInputArrayToProcess" element_types="int int int int str"
                            label="Labels By" name="SelectInputScalars" number_of_elements="5"
                            animateable="0">
        <ArrayListDomain attribute_type="Scalars" name="array_list">
          <RequiredProperties>
            <Property function="Input" name="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array of labels.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty command="SetValue" label="Labels" name="ContourValues"
                            number_of_elements="0" number_of_elements_per_command="1"
                            repeat_command="1" set_number_command="SetNumberOfContours"
                            use_index="1">
        <ArrayRangeDomain name="scalar_range">
          <RequiredProperties>
            <Property function="Input" name="Input" />
            <Property function="ArraySelection" name="SelectInputScalars" />
          </RequiredProperties>
        </ArrayRangeDomain>
        <Documentation>The labels whose surfaces are extracted.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty command="SetComputeNormals" default_values="1" name="ComputeNormals"
                         number_of_elements="1">
        <BooleanDomain name="bool" />
        <Documentation>Write a "Normals" array.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty command="SetComputeGradients" default_values="0" name="ComputeGradients"
                         number_of_elements="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Write a "Gradients" array.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty command="SetComputeScalars" default_values="1" name="ComputeScalars"
                         number_of_elements="1">
        <BooleanDomain name="bool" />
        <Documentation>Write each point's label (colour by label).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty command="SetInterpolateAttributes" default_values="0"
                         name="InterpolateAttributes" number_of_elements="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Interpolate the input's other point arrays onto the surfaces.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty command="SetSharedBoundaries" default_values="0" name="SharedBoundaries"
                         number_of_elements="1">
        <BooleanDomain name="bool" />
        <Documentation>Write each boundary between two labels once, with the two labels as a
        cell array, instead of once per label.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty command="SetBackend" default_values="default" name="Backend"
                            number_of_elements="1" panel_visibility="advanced">
        <StringListDomain name="list">
          <String value="default" />
          <String value="tbb" />
          <String value="openmp" />
          <String value="sequential" />
        </StringListDomain>
        <Documentation>Fleet's SMP backend: default, tbb, openmp or sequential.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty command="SetNumberOfThreads" default_values="0" name="NumberOfThreads"
                         number_of_elements="1" panel_visibility="advanced">
        <IntRangeDomain min="0" max="1024" name="range" />
        <Documentation>Threads for this filter; 0 uses the process-wide setting.</Documentation>
      </IntVectorProperty>
      <PropertyGroup label="Labels">
        <Property name="ContourValues" />
      </PropertyGroup>
      <Hints>
        <Visibility replace_input="2" />
        <ShowInMenu category="Fleet" />
      </Hints>
    </SourceProxy>

    <!-- ================================================================================== -->
    <SourceProxy class="vtkFleetDiscreteFlyingEdges2D" name="FleetLabelContours"
                 label="Fleet Label Contours">
      <Documentation short_help="The outline of every label of a 2D label map."
                     long_help="The outlines of the labels of a 2D label map with Fleet's label core: vtkDiscreteFlyingEdges2D's output.">
        Fleet Label Contours extracts the outline of each chosen label of a 2D label map: the
        segments and scalars of vtkDiscreteFlyingEdges2D.
      </Documentation>
      <InputProperty command="SetInputConnection" name="Input">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <InputArrayDomain attribute_type="point" name="input_array" number_of_components="1" />
        <Documentation>The 2D label map.</Documentation>
      </InputProperty>
      <StringVectorProperty command="SetInputArrayToProcess" element_types="int int int int str"
                            label="Labels By" name="SelectInputScalars" number_of_elements="5"
                            animateable="0">
        <ArrayListDomain attribute_type="Scalars" name="array_list">
          <RequiredProperties>
            <Property function="Input" name="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array of labels.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty command="SetValue" label="Labels" name="ContourValues"
                            number_of_elements="0" number_of_elements_per_command="1"
                            repeat_command="1" set_number_command="SetNumberOfContours"
                            use_index="1">
        <ArrayRangeDomain name="scalar_range">
          <RequiredProperties>
            <Property function="Input" name="Input" />
            <Property function="ArraySelection" name="SelectInputScalars" />
          </RequiredProperties>
        </ArrayRangeDomain>
        <Documentation>The labels whose outlines are extracted.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty command="SetComputeScalars" default_values="1" name="ComputeScalars"
                         number_of_elements="1">
        <BooleanDomain name="bool" />
        <Documentation>Write each point's label.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty command="SetBackend" default_values="default" name="Backend"
                            number_of_elements="1" panel_visibility="advanced">
        <StringListDomain name="list">
          <String value="default" />
          <String value="tbb" />
          <String value="openmp" />
          <String value="sequential" />
        </StringListDomain>
        <Documentation>Fleet's SMP backend: default, tbb, openmp or sequential.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty command="SetNumberOfThreads" default_values="0" name="NumberOfThreads"
                         number_of_elements="1" panel_visibility="advanced">
        <IntRangeDomain min="0" max="1024" name="range" />
        <Documentation>Threads for this filter; 0 uses the process-wide setting.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Fleet" />
      </Hints>
    </SourceProxy>

    <!-- ================================================================================== -->
    <SourceProxy class="vtkFleetFlyingEdgesPlaneCutter" name="FleetSlice" label="Fleet Slice">
      <Documentation short_help="Cut an image by a plane with Fleet's parallel plane cutter."
                     long_help="The cut of a 3D image by any plane with Fleet's slice core: vtkFlyingEdgesPlaneCutter's triangles, on every thread.">
        Fleet Slice cuts a 3D image by a plane (any origin and normal, moved with the plane
        widget) and writes the cut's triangles with the interpolated point arrays, as
        vtkFlyingEdgesPlaneCutter does, on every thread.
      </Documentation>
      <InputProperty command="SetInputConnection" name="Input">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <InputArrayDomain attribute_type="point" name="input_array" />
        <Documentation>The image to cut.</Documentation>
      </InputProperty>
      <StringVectorProperty command="SetInputArrayToProcess" element_types="int int int int str"
                            label="Scalars" name="SelectInputScalars" number_of_elements="5"
                            animateable="0">
        <ArrayListDomain attribute_type="Scalars" name="array_list">
          <RequiredProperties>
            <Property function="Input" name="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array interpolated onto the cut.</Documentation>
      </StringVectorProperty>
      <ProxyProperty command="SetPlane" label="Slice Type" name="CutFunction">
        <ProxyGroupDomain name="groups">
          <Group name="implicit_functions" />
        </ProxyGroupDomain>
        <ProxyListDomain name="proxy_list">
          <Proxy group="implicit_functions" name="Plane" />
        </ProxyListDomain>
        <Documentation>The plane to cut by (its origin and normal, and the plane widget).</Documentation>
      </ProxyProperty>
      <IntVectorProperty command="SetComputeNormals" default_values="0" name="ComputeNormals"
                         number_of_elements="1">
        <BooleanDomain name="bool" />
        <Documentation>Write the plane's normal at every point.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty command="SetInterpolateAttributes" default_values="1"
                         name="InterpolateAttributes" number_of_elements="1">
        <BooleanDomain name="bool" />
        <Documentation>Interpolate the input's point arrays onto the cut.</Documentation>
      </IntVectorProperty>
      <StringVectorProperty command="SetBackend" default_values="default" name="Backend"
                            number_of_elements="1" panel_visibility="advanced">
        <StringListDomain name="list">
          <String value="default" />
          <String value="tbb" />
          <String value="openmp" />
          <String value="sequential" />
        </StringListDomain>
        <Documentation>Fleet's SMP backend: default, tbb, openmp or sequential.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty command="SetNumberOfThreads" default_values="0" name="NumberOfThreads"
                         number_of_elements="1" panel_visibility="advanced">
        <IntRangeDomain min="0" max="1024" name="range" />
        <Documentation>Threads for this filter; 0 uses the process-wide setting.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty command="SetSampleRate" default_values="1 1 1" name="SampleRate"
                         number_of_elements="3" panel_visibility="advanced">
        <IntRangeDomain min="1 1 1" name="range" />
        <Documentation>Downsampling factor along each axis (1 1 1: full resolution).</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Fleet" />
      </Hints>
    </SourceProxy>

  </ProxyGroup>
</ServerManagerConfiguration>
