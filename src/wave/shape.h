// The body's shape: where the surface is along a ray from the centre of mass,
// its normal, and the depth of a point. Receivers, the impact point, theta
// and the layered material all refer to it.
#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/distributed/tria.h>

#include <memory>
#include <string>
#include <vector>

namespace cocoa::wave
{
  using dealii::Point;
  using dealii::Tensor;

  class Shape
  {
  public:
    virtual ~Shape() = default;
    /// Centre of mass of the (homogeneous) body [m]: the origin of theta.
    virtual Point<3>
    centre() const
    {
      return Point<3>();
    }
    /// Where the ray from centre() along the unit vector @p d leaves the body.
    virtual Point<3>
    surface_point(const Tensor<1, 3> &d) const = 0;
    /// Outward unit normal there.
    virtual Tensor<1, 3>
    surface_normal(const Tensor<1, 3> &d) const = 0;
    /// Depth of @p x below the surface along the ray from the centre:
    /// |surface_point - centre| - |x - centre| [m].
    virtual double
    radial_depth(const Point<3> &x) const;
    /// Largest distance of the surface from the centre [m].
    virtual double
    max_radius() const = 0;
    virtual double
    volume() const = 0;
    virtual std::string
    describe() const = 0;
  };

  class SphereShape : public Shape
  {
  public:
    explicit SphereShape(double radius)
      : R(radius)
    {}
    Point<3> surface_point(const Tensor<1, 3> &d) const override { return Point<3>(R * d); }
    Tensor<1, 3> surface_normal(const Tensor<1, 3> &d) const override { return d; }
    double radial_depth(const Point<3> &x) const override { return R - x.norm(); }
    double max_radius() const override { return R; }
    double volume() const override;
    std::string describe() const override;

  private:
    double R;
  };

  /// x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 (semi-axes a, b, c).
  class EllipsoidShape : public Shape
  {
  public:
    EllipsoidShape(double a, double b, double c)
      : axes{{a, b, c}}
    {}
    Point<3>     surface_point(const Tensor<1, 3> &d) const override;
    Tensor<1, 3> surface_normal(const Tensor<1, 3> &d) const override;
    double       max_radius() const override;
    double       volume() const override;
    std::string  describe() const override;

  private:
    std::array<double, 3> axes;
  };

  /// A closed triangulated surface (the boundary of a mesh, or a shape
  /// model), star-shaped about its centre of mass. Rays cast from the centre
  /// tabulate the surface radius on a 1 deg latitude-longitude grid; surface
  /// points and depths use that table (bilinear), normals the facet hit.
  class TriangulatedShape : public Shape
  {
  public:
    /// @p triangles: three vertices each. The centre of mass is that of the
    /// enclosed homogeneous volume.
    explicit TriangulatedShape(std::vector<std::array<Point<3>, 3>> triangles,
                               const std::string &                  source);
    Point<3>     centre() const override { return com; }
    Point<3>     surface_point(const Tensor<1, 3> &d) const override;
    Tensor<1, 3> surface_normal(const Tensor<1, 3> &d) const override;
    double       radial_depth(const Point<3> &x) const override;
    /// Distance of the surface from the centre along @p d, interpolated
    /// bilinearly on the 1 deg table (continuous, used for mesh mapping).
    double       tabulated_radius(const Tensor<1, 3> &d) const;
    double       max_radius() const override { return r_max; }
    double       volume() const override { return vol; }
    std::string  describe() const override;

  private:
    /// Nearest hit along the ray: distance and triangle index (-1: none).
    std::pair<double, int> cast(const Tensor<1, 3> &d) const;
    std::vector<std::array<Point<3>, 3>> tris;
    std::string                          source;
    Point<3>                             com;
    double                               vol = 0, r_max = 0;
    std::vector<double>                  radius_grid; // [lat 0..180][lon 0..360]
  };

  /// The triangles of the boundary of the coarse mesh (all ranks hold it).
  std::vector<std::array<Point<3>, 3>>
  boundary_triangles(const dealii::parallel::distributed::Triangulation<3> &tria);

  /// Read an STL (ASCII or binary) or OBJ file into triangles; throws
  /// InputError naming the file for anything it cannot read.
  std::vector<std::array<Point<3>, 3>>
  read_shape_file(const std::string &path);

  /// Unit direction of latitude/longitude [deg] in the body frame.
  Tensor<1, 3>
  direction(double latitude_deg, double longitude_deg);
} // namespace cocoa::wave
